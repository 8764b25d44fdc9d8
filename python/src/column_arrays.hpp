// The rows of a result table (cornering/io/columns.hpp) as one numpy array
// per column, named and valued as the CSV writes them: the same fields in
// the same order (the varied keys expanded, the vehicle, differential and
// tyre labels from the rows' context), the same numbers (doubles as they
// are, which the CSV prints in their shortest round-trip form), and the same
// rows (one the CSV leaves out, with a number that must be finite and is
// not, is left out here too and counted).
//
// Where the CSV writes an empty field (an optional number that is not
// finite, a flag without a value: `stable` of a quasi-steady state, a part
// the row does not have: a map node without a steady state)
// the column is a numpy.ma.MaskedArray, masked there, with 0 under the mask:
// no array ever holds a NaN.
#pragma once

#include <cornering/io/columns.hpp>
#include <cornering/io/table.hpp>

#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace cornering::python {

class ColumnArrays {
 public:
  /// The columns of `table` as `format` has them (Formats::csv: the CSV's;
  /// Formats::json: the JSON objects', for tables written only there), with
  /// one column per varied key of `keys`.
  ColumnArrays(const ColumnTable& table, const std::vector<std::string>& keys, Formats format = Formats::csv);

  /// Appends a row of `table` (the table given to the constructor); false,
  /// and nothing appended, where the CSV writes no row.
  template <class Row>
  bool add(const Table<Row>& table, const Row& row, const RowContext& context) {
    return add_row(table, &row, context);
  }

  /// Room for `rows` rows in every column (no reallocation, no copy, up to there).
  void reserve(std::size_t rows);

  std::size_t rows() const { return rows_; }
  std::size_t dropped() const { return dropped_; }

  /// [(name, unit, meaning, type, array)] in column order; needs the GIL.
  /// The numbers move into the arrays: call it once.
  pybind11::list to_python();

 private:
  struct Values {
    ColumnInfo info;
    const ColumnTable::Field* field = nullptr;  ///< nullptr: a varied key's column
    std::size_t key = 0;                        ///< which varied key
    std::vector<double> numbers;
    /// A text column's values: each row's word as its index in `words`,
    /// the column's distinct words (a few: kind, labels, stop reasons).
    std::vector<std::uint32_t> codes;
    std::vector<std::string> words;
    std::unordered_map<std::string, std::uint32_t> word_codes;
    std::vector<char> present;  ///< 0 where the CSV field is empty
    bool any_missing = false;
  };
  bool add_row(const ColumnTable& table, const void* row, const RowContext& context);

  std::vector<Values> columns_;
  std::vector<const void*> parts_;
  std::size_t rows_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace cornering::python
