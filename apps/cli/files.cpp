#include "cli/files.hpp"

#include "cli/options.hpp"

namespace cornering::cli {

void check_outputs(const ModelArgs& model, const std::string& output, const std::string& plot,
                   const std::string& metrics) {
  std::vector<NamedFile> outputs = {{"-o", output}};
  if (!plot.empty()) outputs.push_back({"--plot", plot});
  if (!metrics.empty()) outputs.push_back({"--metrics", metrics});
  check_distinct_files(model_inputs(model), outputs);
  check_output_path_or_fail(output);
  if (!metrics.empty()) check_output_path_or_fail(metrics);
  if (!plot.empty()) {
    try {
      check_plot_output(plot);
    } catch (const PlotError& e) {
      throw Failure(e.kind() == PlotError::Kind::bad_input ? kUsageError : kIoError, e.what());
    }
  }
}

void write(const std::string& path, const std::string& text) {
  try {
    write_output(path, text);
  } catch (const OutputError& e) {
    throw output_failure(e);
  }
}

void check_output_path_or_fail(const std::string& path) {
  try {
    check_output_path(path);
  } catch (const OutputError& e) {
    throw Failure(kIoError, e.what());
  }
}

void check_distinct_files(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs) {
  const std::string why = same_file_conflict(inputs, outputs);
  if (!why.empty()) throw Failure(kUsageError, why);
}

std::string read_text_file(const std::string& path) {
  // 1 GiB: /dev/zero must not exhaust the memory; only a regular file is read
  // (a FIFO with no writer would block for ever).
  try {
    return read_input_file(path, std::size_t{1} << 30, "CSV file");
  } catch (const InputError& e) {
    throw Failure(kIoError, e.what());
  }
}

Output::Output(const std::string& path) {
  try {
    file_ = std::make_unique<OutputFile>(path);
  } catch (const OutputError& e) {
    throw output_failure(e);
  }
}
void Output::start_digest() { digesting_ = true; }

void Output::write(std::string_view text) {
  if (digesting_) {
    digest_ = fnv1a(text, digest_);
    digest_lines_ += static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  }
  try {
    file_->write(text);
  } catch (const OutputError& e) {
    throw output_failure(e);
  }
}
void Output::commit() {
  try {
    file_->commit();
  } catch (const OutputError& e) {
    throw output_failure(e);
  }
}

}  // namespace cornering::cli
