// `cornering merge SHARD... -o OUT`: the shard files of one study (--shard
// K/N) joined into exactly the bytes the unsharded run writes.
#include "commands.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace cornering::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output = "-";
};

/// What a shard file's first line says.
struct ShardHeader {
  std::string path;
  std::size_t index = 0, count = 0, begin = 0, end = 0, total = 0;
  std::string unit, study;
};

ShardHeader parse_shard_line(const std::string& path, const std::string& line) {
  ShardHeader h;
  h.path = path;
  std::istringstream in(line);
  std::string tag, kn, range, of, study_word;
  char slash = 0;
  in >> tag >> kn >> h.unit >> range >> of >> h.total >> study_word >> h.study;
  std::istringstream k(kn);
  std::istringstream r(range);
  char open = 0, comma = 0, close = 0;
  const bool ok = tag == "#cornering-shard" && (k >> h.index >> slash) && slash == '/' && (k >> h.count) &&
                  (r >> open >> h.begin >> comma >> h.end >> close) && open == '[' && comma == ',' && close == ')' &&
                  of == "of" && study_word == "study" && !h.study.empty() && h.count > 0 && h.index < h.count &&
                  h.begin <= h.end && h.end <= h.total;
  if (!ok) {
    throw Failure(kUsageError, path + ": not a shard file of `cornering ... --shard K/N` (its first line is not "
                               "\"#cornering-shard K/N ...\")");
  }
  return h;
}

/// A CSV row of a study is a few hundred bytes; a longer line is no shard
/// (/dev/zero, a binary file) and must not fill the memory.
constexpr std::size_t kMaxLine = 1 << 20;

/// Reads a line (without its '\n'); false at the end of the file. Throws
/// Failure for a line longer than kMaxLine.
bool read_line(std::istream& in, std::string& line, const std::string& path) {
  line.clear();
  std::streambuf* buffer = in.rdbuf();
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    line += static_cast<char>(c);
    if (line.size() > kMaxLine) throw Failure(kUsageError, path + ": a line longer than 1 MiB: not a shard file");
  }
}

}  // namespace

Command add_merge(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "merge", "Join the shard files of one study (--shard K/N) into the bytes of the unsharded run");
  sub->add_option("shards", args->inputs, "The shard files, every K of 0..N-1 once, in any order")
      ->required()
      ->type_name("FILE...");
  sub->add_option("-o,--output", args->output, "Output file; - for standard output")
      ->default_str("-")
      ->type_name("FILE");
  return [args]() -> int {
    std::vector<NamedFile> inputs;
    for (const std::string& f : args->inputs) inputs.push_back({"a shard", f});
    check_distinct_files(inputs, {{"-o", args->output}});
    check_output_path_or_fail(args->output);
    // First lines first: every shard of one study, each once, none missing,
    // before a byte is written.
    std::map<std::size_t, ShardHeader> shards;
    for (const std::string& path : args->inputs) {
      std::ifstream in(path, std::ios::binary);
      if (!in) throw Failure(kIoError, "cannot read " + path + ": " + std::strerror(errno));
      std::string line;
      if (!read_line(in, line, path)) throw Failure(kUsageError, path + ": empty, not a shard file");
      const ShardHeader h = parse_shard_line(path, line);
      if (!shards.empty()) {
        const ShardHeader& first = shards.begin()->second;
        if (h.count != first.count || h.total != first.total || h.study != first.study || h.unit != first.unit) {
          throw Failure(kUsageError, path + " is shard " + std::to_string(h.index) + "/" + std::to_string(h.count) +
                                         " of another study than " + first.path + " (study " + h.study + " vs " +
                                         first.study + ")");
        }
      }
      const auto [at, fresh] = shards.emplace(h.index, h);
      if (!fresh) {
        throw Failure(kUsageError, "shard " + std::to_string(h.index) + "/" + std::to_string(h.count) + " is given twice: " +
                                       at->second.path + " and " + path);
      }
    }
    const std::size_t count = shards.begin()->second.count;
    std::string missing;
    for (std::size_t k = 0; k < count; ++k) {
      if (!shards.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    }
    if (!missing.empty()) {
      throw Failure(kUsageError, "shards missing: " + missing + " of " + std::to_string(count) +
                                     " (run them with --shard K/" + std::to_string(count) + ")");
    }
    // Then the rows, shard by shard: one header, every row, each shard's last
    // line checked. The output is a temporary file until all of it is there.
    Output out(args->output);
    std::string header;
    std::vector<std::string> incomplete;
    constexpr std::size_t kBuffer = 1 << 20;
    std::string buffer;
    buffer.reserve(kBuffer + 65536);
    for (const auto& [k, h] : shards) {
      std::ifstream in(h.path, std::ios::binary);
      if (!in) throw Failure(kIoError, "cannot read " + h.path + ": " + std::strerror(errno));
      std::string line;
      read_line(in, line, h.path);  // the shard line
      std::string columns;
      if (!read_line(in, columns, h.path)) throw Failure(kNoSteadyState, h.path + ": shard " + std::to_string(k) + " is cut short");
      if (header.empty()) {
        header = columns;
        buffer += header + "\n";
      } else if (columns != header) {
        throw Failure(kUsageError, h.path + ": its columns differ from " + shards.begin()->second.path + "'s");
      }
      std::string end_state;
      while (read_line(in, line, h.path)) {
        if (line.rfind("#cornering-shard-end ", 0) == 0) {
          end_state = line.substr(line.rfind(' ') + 1);
          if (in.rdbuf()->sgetc() != std::char_traits<char>::eof()) {
            throw Failure(kUsageError, h.path + ": rows after its end line");
          }
          break;
        }
        buffer += line;
        buffer += '\n';
        if (buffer.size() >= kBuffer) {
          out.write(buffer);
          buffer.clear();
        }
      }
      const std::string name = h.path + " (shard " + std::to_string(k) + "/" + std::to_string(count) + ")";
      if (end_state.empty()) {
        throw Failure(kNoSteadyState, name + " has no end line: the run failed or is still running; run it again");
      }
      if (end_state == "interrupted") throw Failure(kNoSteadyState, name + " was interrupted; run it again");
      if (end_state == "incomplete") {
        incomplete.push_back(name);
      } else if (end_state != "complete") {
        throw Failure(kUsageError, name + ": unknown end line \"" + printable_line(end_state) + "\"");
      }
    }
    out.write(buffer);
    out.commit();
    for (const std::string& s : incomplete) {
      std::cerr << "cornering merge: " << s << " has curves or steady states that did not complete (as its run said)\n";
    }
    return incomplete.empty() ? kOk : kNoSteadyState;
  };
}

}  // namespace cornering::cli
