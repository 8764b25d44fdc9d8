#include "cornering/io/csv.hpp"
#include "cornering/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace cornering {

namespace {

using Field = ColumnTable::Field;
using Source = ColumnTable::Source;

/// The room of any field but a text: a double's shortest form is at most 24
/// bytes, a separator one.
constexpr std::size_t kFieldBytes = 32;

/// The most bytes `text` takes as a field.
std::size_t text_bytes(std::string_view text) { return 2 * text.size() + 2; }

/// Writes `text` at `at` as RFC 4180 wants a field: quoted when it holds a
/// comma or a quote (a quote doubled); a control character, which no reader
/// expects in a field, is written as '?'. At most text_bytes(text) bytes.
char* put_text(char* at, std::string_view text) {
  const bool quote = text.find_first_of(",\"") != std::string_view::npos;
  if (quote) *at++ = '"';
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      *at++ = '?';
      continue;
    }
    *at++ = c;
    if (c == '"') *at++ = '"';
  }
  if (quote) *at++ = '"';
  return at;
}

/// `text` as a field (put_text).
std::string text_field(std::string_view text) {
  std::string field(text_bytes(text), '\0');
  field.resize(static_cast<std::size_t>(put_text(&field[0], text) - field.data()));
  return field;
}

std::string tyre_label(const Model& model) {
  std::string label(to_string(model.tyre()));
  if (model.tyre() != TyreModel::magic_formula) return label;
  const Vehicle& v = model.vehicle();
  auto file = [](const TyreSpec& t) {
    return t.kind == TyreKind::property_file ? std::filesystem::path(t.property_file).filename().string()
           : t.kind == TyreKind::custom      ? std::string("custom")
                                             : std::string("isotropic");
  };
  if (v.front_tyre.kind == TyreKind::isotropic_magic_formula && v.rear_tyre.kind == TyreKind::isotropic_magic_formula) {
    return label;
  }
  const std::string front = file(v.front_tyre);
  const std::string rear = file(v.rear_tyre);
  return label + " " + (front == rear ? front : front + "/" + rear);
}

}  // namespace

ModelLabels model_labels(const Model& model) {
  return {model.vehicle().name, std::string(to_string(model.differential())), tyre_label(model)};
}

CsvWriter::CsvWriter(std::vector<std::string> keys) : keys_(std::move(keys)) {}

void CsvWriter::context(const ModelLabels& labels) {
  labels_[0] = text_field(labels.vehicle);
  labels_[1] = text_field(labels.differential);
  labels_[2] = text_field(labels.tyre);
}

void CsvWriter::context(const std::vector<double>& values) {
  if (values.size() != keys_.size()) {
    throw OptionsError("CsvWriter: " + std::to_string(values.size()) + " values for " +
                                std::to_string(keys_.size()) + " varied keys");
  }
  values_.clear();
  for (double v : values) values_.push_back(format_double(v));
}

void CsvWriter::header(const ColumnTable& table) {
  bool first = true;
  for (const std::string& name : table.names(keys_)) {
    if (!first) text_ += ',';
    text_ += name;
    first = false;
  }
  text_ += '\n';
}

bool CsvWriter::write_row(const ColumnTable& table, const void* row) {
  parts_.resize(table.parts().size());
  table.resolve(row, parts_.data());
  // The fields go into one stack buffer and the string grows once per row:
  // appending field by field made small copies the largest cost of a study.
  char buffer[2048];
  char* at = buffer;
  char* const end = buffer + sizeof buffer;
  const std::size_t mark = text_.size();
  auto flush = [&] {
    text_.append(buffer, at);
    at = buffer;
  };
  auto room = [&](std::size_t n) {
    if (static_cast<std::size_t>(end - at) < n) flush();
    return static_cast<std::size_t>(end - at) >= n;
  };
  bool first = true;
  auto separator = [&] {
    if (!first) *at++ = ',';
    first = false;
  };
  // A field of known text (a label, a key's value).
  auto put = [&](const std::string& field) {
    room(1);
    separator();
    if (room(field.size())) {
      at = std::copy(field.begin(), field.end(), at);
    } else {
      text_.append(field);
    }
  };
  for (const Field& f : table.fields()) {
    if (f.formats == Formats::json) continue;
    if (f.source == Source::label) {
      put(labels_[f.index]);
      continue;
    }
    if (f.source == Source::keys) {
      for (std::size_t k = 0; k < keys_.size(); ++k) put(k < values_.size() ? values_[k] : std::string());
      continue;
    }
    room(kFieldBytes);
    separator();
    const void* part = parts_[f.part];
    if (!part) continue;  // the row has no such part: an empty field
    switch (f.info.type) {
      case ColumnType::text: {
        const std::string_view t = f.text(f.column, part);
        if (room(text_bytes(t))) {
          at = put_text(at, t);
        } else {  // longer than the buffer
          flush();
          text_ += text_field(t);
        }
        break;
      }
      case ColumnType::number: {
        const double v = f.number(f.column, part);
        if (!std::isfinite(v)) {
          text_.resize(mark);
          return false;
        }
        at = std::to_chars(at, end, v).ptr;
        break;
      }
      case ColumnType::optional_number: {
        const double v = f.number(f.column, part);
        if (std::isfinite(v)) at = std::to_chars(at, end, v).ptr;  // else empty
        break;
      }
      case ColumnType::integer: {
        const double v = f.number(f.column, part);
        if (!(std::abs(v) < 9e18)) {  // not finite, or no long long
          text_.resize(mark);
          return false;
        }
        at = std::to_chars(at, end, static_cast<long long>(v)).ptr;
        break;
      }
      case ColumnType::flag: {  // 1 or 0; empty where it has no value (NaN)
        const double v = f.number(f.column, part);
        if (!std::isnan(v)) *at++ = v != 0.0 ? '1' : '0';
        break;
      }
    }
  }
  room(1);
  *at++ = '\n';
  flush();
  return true;
}

}  // namespace cornering
