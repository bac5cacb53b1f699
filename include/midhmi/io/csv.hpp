#pragma once
// Numeric CSV tables with a header row, read by column name. Every error
// names the file, the line and the column.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace midhmi::io {

/// A numeric CSV table with a header row, read by column name; errors name file, line and column.
class CsvTable {
 public:
  /// Reads a file: first non-comment line is the header, every other
  /// non-empty line a row of finite numbers. Lines starting with '#' are
  /// comments. Throws InputError ("imu.csv:12: column 'gx': 'abc' is not a number").
  static CsvTable read(const std::filesystem::path& path);
  /// The same from text in memory; `source` names it in errors.
  static CsvTable parse(std::string_view text, std::string source);

  /// The file name (or `source` given to parse()), for messages.
  const std::string& source() const noexcept { return source_; }
  const std::vector<std::string>& header() const noexcept { return header_; }  ///< column names, in file order
  std::size_t rows() const noexcept { return line_of_row_.size(); }  ///< data rows
  std::size_t cols() const noexcept { return header_.size(); }  ///< columns

  /// Whether the header has a column called `name`.
  bool has_column(std::string_view name) const noexcept;
  /// Index of a column; InputError naming the file and the columns it has.
  std::size_t column_index(std::string_view name) const;
  /// The value at `row`, `col` (both in range; unchecked).
  double value(std::size_t row, std::size_t col) const noexcept { return values_[row * header_.size() + col]; }
  /// A whole column by name; InputError naming the file and the columns it has.
  std::vector<double> column(std::string_view name) const;
  /// 1-based line number of a data row in the source.
  std::size_t line_of(std::size_t row) const noexcept { return line_of_row_[row]; }

  /// InputError naming the first line where `name` does not increase strictly.
  void require_increasing(std::string_view name) const;

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<double> values_;  // row-major
  std::vector<std::size_t> line_of_row_;
};

/// Writes a numeric CSV with a header; each value as the shortest text that
/// reads back to the same double (core/number_format.hpp), so a CSV loses nothing.
class CsvWriter {
 public:
  /// Writes the header to `out`, which must outlive the writer.
  CsvWriter(std::ostream& out, std::vector<std::string> header);
  /// One row: cols() values (not checked), each round-tripping exactly.
  void row(std::span<const double> values);
  std::size_t cols() const noexcept { return cols_; }  ///< columns of the header

 private:
  std::ostream& out_;
  std::size_t cols_;
  std::string line_;  // one row's text, reused
};

}  // namespace midhmi::io
