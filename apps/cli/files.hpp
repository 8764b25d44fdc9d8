// The files of a run: inputs read whole, outputs checked before any work
// and written whole, no output that is an input.
#pragma once

#include "cli/failure.hpp"
#include "cornering/cornering.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cornering::cli {

struct ModelArgs;

/// FNV-1a, 64 bits: the fingerprints and checksums of shards.
inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffset) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// Before any work: the output `-o`, the picture `--plot` and the table
/// `--metrics` (each when given) are distinct from the inputs and each
/// other, and can be written (kUsageError for a bad picture name, kIoError for
/// an unwritable place).
void check_outputs(const ModelArgs& model, const std::string& output, const std::string& plot,
                   const std::string& metrics = "");

/// Writes a finished output, mapping I/O failures to kIoError.
void write(const std::string& path, const std::string& text);

/// check_output_path, mapping failure to kIoError.
void check_output_path_or_fail(const std::string& path);
/// Refuses (kUsageError) a run whose output is one of its inputs or another of its outputs.
void check_distinct_files(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

/// The whole text of an input file, at most 1 GiB (kIoError if it cannot be read).
std::string read_text_file(const std::string& path);
/// plot_curves, mapping PlotError to exit codes.
void plot_or_fail(const std::string& csv_text, const std::string& output, const PlotOptions& options);
/// plot_table, mapping PlotError to exit codes.
void plot_table_or_fail(const CurveTable& table, const std::string& output, const PlotOptions& options);
/// Renders a figure of `cornering paper --plot` beside its CSV.
void plot_paper_figure(const std::string& csv_path, const std::string& file, const std::string& title);

/// An OutputFile whose failures are Failure(kIoError).
/// With start_digest(), every byte written from then on is counted into a
/// checksum and a line count (a shard's end line carries them).
class Output {
 public:
  explicit Output(const std::string& path);
  void write(std::string_view text);
  void commit();
  void start_digest();
  std::uint64_t digest() const { return digest_; }
  std::size_t digest_lines() const { return digest_lines_; }

 private:
  std::unique_ptr<OutputFile> file_;
  bool digesting_ = false;
  std::uint64_t digest_ = kFnvOffset;
  std::size_t digest_lines_ = 0;
};

}  // namespace cornering::cli
