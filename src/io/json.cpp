#include "cornering/io/json.hpp"

#include "cornering/io/text.hpp"

#include <charconv>
#include <cmath>

namespace cornering {

JsonWriter::JsonWriter(int pretty_depth) : pretty_depth_(pretty_depth) {}

void JsonWriter::indent(std::size_t depth) {
  text_ += '\n';
  text_.append(2 * depth, ' ');
}

void JsonWriter::before_value() {
  if (stack_.empty()) {
    if (started_) throw JsonError("JSON: a second value after the complete first one");
    started_ = true;
    return;
  }
  Level& level = stack_.back();
  if (level.object) {
    if (!have_key_) throw JsonError("JSON: an object member without a key");
    have_key_ = false;
    return;  // key() wrote the separator
  }
  if (!level.empty) text_ += ',';
  level.empty = false;
  if (level.pretty) indent(stack_.size());
}

void JsonWriter::after_value() {
  if (stack_.empty()) text_ += '\n';  // a complete document ends its line
}

void JsonWriter::open(bool object, char bracket) {
  before_value();
  text_ += bracket;
  stack_.push_back({object, true, static_cast<int>(stack_.size()) < pretty_depth_});
}

void JsonWriter::close(bool object, char bracket) {
  if (stack_.empty() || stack_.back().object != object || have_key_) {
    throw JsonError(std::string("JSON: '") + bracket + "' does not close the open container");
  }
  const Level level = stack_.back();
  stack_.pop_back();
  if (level.pretty && !level.empty) indent(stack_.size());
  text_ += bracket;
  after_value();
}

JsonWriter& JsonWriter::begin_object() {
  open(true, '{');
  return *this;
}
JsonWriter& JsonWriter::end_object() {
  close(true, '}');
  return *this;
}
JsonWriter& JsonWriter::begin_array() {
  open(false, '[');
  return *this;
}
JsonWriter& JsonWriter::end_array() {
  close(false, ']');
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (stack_.empty() || !stack_.back().object || have_key_) throw JsonError("JSON: a key outside an object");
  Level& level = stack_.back();
  if (!level.empty) text_ += ',';
  level.empty = false;
  if (level.pretty) indent(stack_.size());
  quote(name);
  text_ += level.pretty ? ": " : ":";
  have_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::number(double x) {
  if (!std::isfinite(x)) throw JsonError("JSON: a number must be finite, got " + format_double(x));
  before_value();
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip
  text_.append(buffer, r.ptr);
  after_value();
  return *this;
}

namespace {

/// The length of the well-formed UTF-8 sequence at the start of `s` (RFC 3629:
/// no overlong forms, no surrogates, nothing above U+10FFFF), or 0.
std::size_t utf8_length(std::string_view s) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;  // not a surrogate
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (s.size() < n || b(1) < lo || b(1) > hi) return 0;
  for (std::size_t i = 2; i < n; ++i) {
    if ((b(i) & 0xC0) != 0x80) return 0;
  }
  return n;
}

}  // namespace

void JsonWriter::quote(std::string_view s) {
  // JSON text is UTF-8 (RFC 8259): a byte that starts no well-formed sequence
  // (a file name in Latin-1, a cut character) becomes U+FFFD.
  text_ += '"';
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i];
    switch (c) {
      case '"': text_ += "\\\""; ++i; continue;
      case '\\': text_ += "\\\\"; ++i; continue;
      case '\n': text_ += "\\n"; ++i; continue;
      case '\r': text_ += "\\r"; ++i; continue;
      case '\t': text_ += "\\t"; ++i; continue;
      default: break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20) {
      static const char hex[] = "0123456789abcdef";
      text_ += "\\u00";
      text_ += hex[(u >> 4) & 0xf];
      text_ += hex[u & 0xf];
      ++i;
      continue;
    }
    const std::size_t n = utf8_length(s.substr(i));
    if (n == 0) {
      text_ += "\\ufffd";
      ++i;
    } else {
      text_.append(s.data() + i, n);
      i += n;
    }
  }
  text_ += '"';
}

JsonWriter& JsonWriter::string(std::string_view s) {
  before_value();
  quote(s);
  after_value();
  return *this;
}

JsonWriter& JsonWriter::boolean(bool b) {
  before_value();
  text_ += b ? "true" : "false";
  after_value();
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  text_ += "null";
  after_value();
  return *this;
}

namespace {

using Field = ColumnTable::Field;
using Source = ColumnTable::Source;

std::string_view label_of(const ModelLabels& labels, std::size_t index) {
  return index == 0 ? labels.vehicle : index == 1 ? labels.differential : labels.tyre;
}

}  // namespace

bool write_row(JsonWriter& json, const ColumnTable& table, const void* row, const RowContext& context, bool object) {
  const std::size_t n = table.parts().size();
  const void* stack[16];
  std::vector<const void*> heap;
  const void** parts = stack;
  if (n > 16) {
    heap.resize(n);
    parts = heap.data();
  }
  table.resolve(row, parts);
  // Every value is checked before anything is written.
  for (const Field& f : table.fields()) {
    if (f.formats == Formats::csv) continue;
    if (f.source == Source::keys) {
      for (double v : context.values) {
        if (!std::isfinite(v)) return false;
      }
    } else if (f.source == Source::part && parts[f.part] &&
               (f.info.type == ColumnType::number || f.info.type == ColumnType::integer) &&
               !std::isfinite(f.number(f.column, parts[f.part]))) {
      return false;
    }
  }
  if (object) json.begin_object();
  int open = -1;        // the part whose object the members go into (-1: the row's own)
  bool absent = false;  // that part is absent: its object is null
  for (const Field& f : table.fields()) {
    if (f.formats == Formats::csv) continue;
    if (f.object != open) {
      if (open >= 0 && !absent) json.end_object();
      open = f.object;
      absent = false;
      if (open >= 0) {
        json.key(table.parts()[static_cast<std::size_t>(open)].layout.json_object);
        absent = parts[open] == nullptr;
        if (absent) {
          json.null();
        } else {
          json.begin_object();
        }
      }
    }
    if (absent) continue;
    switch (f.source) {
      case Source::label: json.key(f.info.name).string(label_of(context.labels, f.index)); continue;
      case Source::keys:
        for (std::size_t k = 0; k < context.keys.size(); ++k) {
          json.key(context.keys[k]);
          if (k < context.values.size()) {
            json.number(context.values[k]);
          } else {
            json.null();
          }
        }
        continue;
      case Source::part: break;
    }
    const void* part = parts[f.part];
    if (!part && f.formats == Formats::json) continue;  // a JSON-only part the row does not have: no member
    json.key(f.info.name);
    if (!part) {
      json.null();
      continue;
    }
    switch (f.info.type) {
      case ColumnType::text: json.string(f.text(f.column, part)); break;
      case ColumnType::number:
      case ColumnType::integer: json.number(f.number(f.column, part)); break;
      case ColumnType::optional_number: {
        const double v = f.number(f.column, part);
        if (std::isfinite(v)) {
          json.number(v);
        } else {
          json.null();
        }
        break;
      }
      case ColumnType::flag: {  // true or false; null where it has no value (NaN)
        const double v = f.number(f.column, part);
        if (std::isnan(v)) {
          json.null();
        } else {
          json.boolean(v != 0.0);
        }
        break;
      }
    }
  }
  if (open >= 0 && !absent) json.end_object();
  if (object) json.end_object();
  return true;
}

}  // namespace cornering
