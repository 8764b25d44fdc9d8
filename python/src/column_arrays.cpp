#include "column_arrays.hpp"

#include <cornering/io/io_enums.hpp>

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace py = pybind11;

namespace cornering::python {

using Field = ColumnTable::Field;
using Source = ColumnTable::Source;

ColumnArrays::ColumnArrays(const ColumnTable& table, const std::vector<std::string>& keys, Formats format) {
  const Formats other = format == Formats::csv ? Formats::json : Formats::csv;
  for (const Field& f : table.fields()) {
    if (f.formats == other) continue;
    if (f.source == Source::keys) {
      for (std::size_t k = 0; k < keys.size(); ++k) {
        Values v;
        v.info.name = keys[k];
        v.info.type = ColumnType::number;
        v.info.meaning = "a varied key of the study";
        v.key = k;
        columns_.push_back(std::move(v));
      }
      continue;
    }
    Values v;
    v.info = f.info;
    v.field = &f;
    columns_.push_back(std::move(v));
  }
}

void ColumnArrays::reserve(std::size_t rows) {
  for (Values& c : columns_) {
    (c.info.type == ColumnType::text ? static_cast<void>(c.codes.reserve(rows)) : c.numbers.reserve(rows));
    c.present.reserve(rows);
  }
}

namespace {

/// The code of `word` in column `c`, added to its words when new.
std::uint32_t code_of(std::string_view word, std::vector<std::string>& words,
                      std::unordered_map<std::string, std::uint32_t>& codes, std::uint32_t last) {
  if (last < words.size() && words[last] == word) return last;  // a run of the same word (a curve's labels)
  std::string key(word);
  const auto it = codes.find(key);
  if (it != codes.end()) return it->second;
  const auto code = static_cast<std::uint32_t>(words.size());
  words.push_back(key);
  codes.emplace(std::move(key), code);
  return code;
}

}  // namespace

bool ColumnArrays::add_row(const ColumnTable& table, const void* row, const RowContext& context) {
  parts_.resize(table.parts().size());
  table.resolve(row, parts_.data());
  // First the checks of CsvWriter::write_row: a row it would not write is not added.
  for (const Values& c : columns_) {
    if (!c.field || c.field->source != Source::part || !parts_[c.field->part]) continue;
    const ColumnType type = c.info.type;
    if (type != ColumnType::number && type != ColumnType::integer) continue;
    const double x = c.field->number(c.field->column, parts_[c.field->part]);
    if (type == ColumnType::number ? !std::isfinite(x) : !(std::abs(x) < 9e18)) {
      ++dropped_;
      return false;
    }
  }
  const ModelLabels& l = context.labels;
  const std::string* labels[3] = {&l.vehicle, &l.differential, &l.tyre};
  for (Values& c : columns_) {
    if (!c.field) {  // a varied key: the variant's value, empty where not given
      const bool given = c.key < context.values.size();
      c.numbers.push_back(given ? context.values[c.key] : 0.0);
      c.present.push_back(given);
      c.any_missing = c.any_missing || !given;
      continue;
    }
    const std::uint32_t last = c.codes.empty() ? 0 : c.codes.back();
    if (c.field->source == Source::label) {
      c.codes.push_back(code_of(*labels[c.field->index], c.words, c.word_codes, last));
      c.present.push_back(1);
      continue;
    }
    const void* part = parts_[c.field->part];
    bool present = part != nullptr;
    if (c.info.type == ColumnType::text) {
      const std::string_view word = present ? c.field->text(c.field->column, part) : std::string_view();
      c.codes.push_back(code_of(word, c.words, c.word_codes, last));
    } else {
      const double x = present ? c.field->number(c.field->column, part) : 0.0;
      if (c.info.type == ColumnType::optional_number && !std::isfinite(x)) present = false;
      // A flag without a value (NaN: `stable` of a quasi-steady state, not judged) is empty in the CSV.
      if (c.info.type == ColumnType::flag && std::isnan(x)) present = false;
      c.numbers.push_back(present ? x : 0.0);
    }
    c.present.push_back(present);
    c.any_missing = c.any_missing || !present;
  }
  ++rows_;
  return true;
}

namespace {

/// The words of a text column as a numpy str array: its distinct words one
/// str each, then numpy's take() by the rows' codes.
py::object text_array(const std::vector<std::uint32_t>& codes, const std::vector<std::string>& words) {
  py::module_ numpy = py::module_::import("numpy");
  py::list distinct;
  for (const std::string& w : words) distinct.append(py::str(w));
  if (words.empty()) distinct.append(py::str(""));
  py::object vocabulary = numpy.attr("array")(distinct, py::arg("dtype") = py::str("str"));
  py::array_t<std::uint32_t> index(static_cast<py::ssize_t>(codes.size()));
  std::copy(codes.begin(), codes.end(), index.mutable_data());
  return vocabulary.attr("take")(index);
}

/// The column's doubles as a numpy array that owns them: moved, not copied.
py::array_t<double> owned_array(std::vector<double>& numbers) {
  auto* owned = new std::vector<double>(std::move(numbers));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free_when_done);
}

template <class T>
py::array_t<T> numeric_array(const std::vector<double>& numbers) {
  py::array_t<T> a(static_cast<py::ssize_t>(numbers.size()));
  T* out = a.mutable_data();
  for (std::size_t i = 0; i < numbers.size(); ++i) out[i] = static_cast<T>(numbers[i]);
  return a;
}

}  // namespace

py::list ColumnArrays::to_python() {
  py::list out;
  py::object masked = py::module_::import("numpy.ma").attr("masked_array");
  for (Values& c : columns_) {
    py::object values;
    switch (c.info.type) {
      case ColumnType::text: values = text_array(c.codes, c.words); break;
      case ColumnType::integer: values = numeric_array<long long>(c.numbers); break;
      case ColumnType::flag: {
        py::array_t<bool> a(static_cast<py::ssize_t>(c.numbers.size()));
        bool* data = a.mutable_data();
        for (std::size_t i = 0; i < c.numbers.size(); ++i) data[i] = c.numbers[i] != 0.0;
        values = a;
        break;
      }
      case ColumnType::number:
      case ColumnType::optional_number: values = owned_array(c.numbers); break;
    }
    // A column that can be empty in the CSV is masked there (always so for
    // an optional number, so that its type does not depend on the data).
    if (c.info.type != ColumnType::text && (c.any_missing || c.info.type == ColumnType::optional_number)) {
      py::array_t<bool> mask(static_cast<py::ssize_t>(c.present.size()));
      bool* m = mask.mutable_data();
      for (std::size_t i = 0; i < c.present.size(); ++i) m[i] = !c.present[i];
      values = masked(values, py::arg("mask") = mask);
    }
    out.append(py::make_tuple(c.info.name, std::string(c.info.unit), std::string(c.info.meaning),
                              std::string(to_string(c.info.type)), values));
  }
  return out;
}

}  // namespace cornering::python
