// How a result type is described once: a table of its columns (name, unit,
// meaning, type, how the value is read), made of the columns of the row and
// of its parts. The CSV header and rows (csv.hpp), the JSON objects
// (json.hpp), the plots' axis labels (find_column) and the column lists of
// --help all come from that one description. The tables themselves are in
// columns.hpp.
//
//   Table<CurvePoint> t("curve point");
//   t.add(steady_state_table(), [](const CurvePoint& p) { return &p.state; })  // its state's columns
//    .add(curve_point_columns());                                              // then its own
//
// A table is built once (the standard ones are function-local statics) and
// only read afterwards, so one table serves any number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cornering {

/// How a column's values are written.
enum class ColumnType {
  text,             ///< a word ("speed", "fold"); CSV quoting where needed (RFC 4180)
  number,           ///< always a finite number (a row with a non-finite one is not written)
  optional_number,  ///< a number, or empty (CSV) / null (JSON) where not finite
  integer,          ///< a whole number: its digits in CSV (no "1e+06"), a number in JSON
  flag,             ///< 1 or 0 (CSV), true or false (JSON); empty / null where the value is NaN
};

/// One column of rows of type Row. Numbers are SI units and radians.
template <class Row>
struct Column {
  std::string_view name;     ///< the CSV header and JSON member name
  std::string_view unit;     ///< SI unit ("m/s^2", "rad"; "-" dimensionless; "" for text and flags)
  std::string_view meaning;  ///< for people (--help, the README)
  ColumnType type = ColumnType::number;
  double (*number)(const Row&) = nullptr;          ///< number, optional_number, integer, flag (0 or 1)
  std::string_view (*text)(const Row&) = nullptr;  ///< text
  /// The axis label of a picture, gnuplot enhanced text ("lateral acceleration
  /// a_y"); the plot adds the unit (an angle drawn in degrees). Empty: the
  /// column is drawn under its own name.
  std::string_view label = {};
};

/// Which outputs a column or part appears in.
enum class Formats : std::uint8_t { both, csv, json };

/// How a part of a row is written (Table::add of a part).
struct PartLayout {
  /// JSON: the part's members go into an object under this key, `null` where
  /// the row has no such part; empty: among the row's own members, each
  /// `null` where the row has no such part. CSV: always the row's own fields,
  /// empty where the row has no such part.
  std::string_view json_object = {};
  /// Where the part appears. A JSON-only part is left out (no member at all)
  /// of a row that does not have it.
  Formats formats = Formats::both;
};

/// One column of a table as the writers and find_column see it.
struct ColumnInfo {
  std::string name;  ///< with its suffix ("delta_at_4")
  std::string_view unit, meaning, label;
  ColumnType type = ColumnType::number;
};

/// What the vehicle, differential and tyre columns say of a model: the
/// vehicle's name, the differential and the tyre model as the command line
/// spells them, a tyre property file by its file name ("magic-formula
/// front.tir/rear.tir"). model_labels() (csv.hpp) gives them.
struct ModelLabels {
  std::string vehicle;
  std::string differential;
  std::string tyre;
};

/// What a row's label and key columns say: the model it was computed with
/// and, in a study, the varied keys and the variant's values. The same for
/// many rows, so the writers take it once (CsvWriter::context) or per call.
struct RowContext {
  ModelLabels labels;             ///< empty until set
  std::vector<std::string> keys;  ///< the varied keys' names
  std::vector<double> values;     ///< their values, one per key (empty: the fields are empty)
};

/// A table whatever its row type: what the writers (csv.cpp, json.cpp) read.
/// Build one through Table<Row>.
class ColumnTable {
 public:
  /// Where a field's value comes from.
  enum class Source : std::uint8_t {
    part,   ///< a column of the row or of one of its parts
    label,  ///< RowContext's vehicle, differential, tyre (index 0, 1, 2)
    keys,   ///< RowContext's varied keys: one field each, written in place of this one
  };
  struct Field {
    ColumnInfo info;
    Source source = Source::part;
    Formats formats = Formats::both;
    std::uint16_t part = 0;   ///< the part it reads (0: the row)
    std::uint16_t index = 0;  ///< the label (Source::label)
    /// The JSON object it sits in (the index of a part with a json_object), -1: the row's own members.
    std::int16_t object = -1;
    /// Its name ends in a per-run suffix ("delta_at_4"): find() takes the
    /// name as a stem (the tables find_column searches are built with the
    /// suffix "_at_", so that "delta_at_" finds "delta_at_4").
    bool suffixed = false;
    const void* column = nullptr;  ///< the Column<Part>
    double (*number)(const void* column, const void* part) = nullptr;
    std::string_view (*text)(const void* column, const void* part) = nullptr;
  };
  /// A part of the row: read from part `parent` through a projection that
  /// gives nullptr where the row has none (a map node without a state).
  struct Part {
    std::uint16_t parent = 0;
    void (*projection)() = nullptr;  ///< the typed projection, called through `of`
    const void* (*of)(void (*projection)(), const void* parent, std::size_t arg) = nullptr;
    std::size_t arg = 0;
    PartLayout layout;
  };
  /// What a row is ("steady state", "curve point").
  std::string_view name() const { return name_; }
  const std::vector<Field>& fields() const { return fields_; }
  const std::vector<Part>& parts() const { return parts_; }
  /// The parts of `row` into `parts` (parts().size() of them): parts[0] is
  /// the row, parts[k] that part or nullptr where the row has none.
  void resolve(const void* row, const void** parts) const;

  /// The column names in order, the varied keys as `keys` says (RowContext),
  /// for a header; `placeholder` instead when not empty ("the varied keys").
  std::vector<std::string> names(const std::vector<std::string>& keys = {}, std::string_view placeholder = {},
                                 Formats format = Formats::csv) const;
  /// The names joined by `separator`, the varied keys as `placeholder`:
  /// the column lists of --help ("Fz,kappa,alpha,...").
  std::string list(std::string_view separator = ",", std::string_view placeholder = "the varied keys",
                   Formats format = Formats::csv) const;
  /// The field of that name (exactly, or by its stem for a suffixed one); nullptr if none.
  const ColumnInfo* find(std::string_view name) const;

 protected:
  explicit ColumnTable(std::string_view name) : name_(name) {}
  /// Appends `other`'s fields and parts, its row read from part
  /// `parent` of this table through `of`.
  void append(const ColumnTable& other, void (*projection)(), decltype(Part::of) of, std::size_t arg,
              const PartLayout& layout, const std::string& suffix);
  void append_label(std::uint16_t index, std::string_view name, std::string_view meaning, Formats formats);
  void append_keys(Formats formats);

  std::string name_;
  std::vector<Field> fields_;
  std::vector<Part> parts_ = {Part{}};
};

/// The table of a result type whose rows are of type Row.
template <class Row>
class Table : public ColumnTable {
  // (Aliases, so that a lambda converts: Part is deduced from the table alone.)
  template <class Part>
  using Projection = typename std::enable_if<true, const Part* (*)(const Row&)>::type;
  template <class Part>
  using NthProjection = typename std::enable_if<true, const Part* (*)(const Row&, std::size_t)>::type;

 public:
  explicit Table(std::string_view name) : ColumnTable(name) {}

  /// Columns read from the row. `columns` must outlive the table (a static list).
  Table& add(const std::vector<Column<Row>>& columns) {
    for (const Column<Row>& c : columns) {
      Field f;
      f.info = {std::string(c.name), c.unit, c.meaning, c.label, c.type};
      f.column = &c;
      f.number = c.number ? &call_number : nullptr;
      f.text = c.text ? &call_text : nullptr;
      fields_.push_back(std::move(f));
    }
    return *this;
  }
  /// The columns of `part` (another table), read from what `of(row)` points
  /// to; nullptr: the row has no such part (its fields empty, or null).
  template <class Part>
  Table& add(const Table<Part>& part, Projection<Part> of, const PartLayout& layout = {}) {
    append(part, reinterpret_cast<void (*)()>(of), &project<Part>, 0, layout, std::string());
    return *this;
  }
  /// The same for the `arg`-th of a repeated part (the metrics at each
  /// --at-ay), each column's name followed by `suffix` ("_at_4").
  template <class Part>
  Table& add(const Table<Part>& part, NthProjection<Part> of, std::size_t arg, const std::string& suffix) {
    append(part, reinterpret_cast<void (*)()>(of), &project_nth<Part>, arg, {}, suffix);
    return *this;
  }
  /// The vehicle, differential and tyre columns, from the RowContext.
  Table& labels(Formats formats = Formats::both) {
    append_label(0, "vehicle", "the vehicle file's name", formats);
    append_label(1, "differential", "locked, open or limited-slip", formats);
    append_label(2, "tyre", "the tyre model (with a tyre property file's name)", formats);
    return *this;
  }
  /// A study's varied keys, one column each, from the RowContext.
  Table& keys(Formats formats = Formats::both) {
    append_keys(formats);
    return *this;
  }

 private:
  static double call_number(const void* column, const void* row) {
    return static_cast<const Column<Row>*>(column)->number(*static_cast<const Row*>(row));
  }
  static std::string_view call_text(const void* column, const void* row) {
    return static_cast<const Column<Row>*>(column)->text(*static_cast<const Row*>(row));
  }
  template <class Part>
  static const void* project(void (*projection)(), const void* row, std::size_t) {
    return reinterpret_cast<const Part* (*)(const Row&)>(projection)(*static_cast<const Row*>(row));
  }
  template <class Part>
  static const void* project_nth(void (*projection)(), const void* row, std::size_t arg) {
    return reinterpret_cast<const Part* (*)(const Row&, std::size_t)>(projection)(*static_cast<const Row*>(row), arg);
  }
};

}  // namespace cornering
