// The one CSV reader of ovallab's own tables (series.csv, trade.csv, points.csv, a snapshot's
// particles.csv and contacts.csv): a header row, then rows of exactly as many cells, every
// cell checked when it is read, so that each error names the file, the line and the column.
// A cell may be quoted ("a, b", with "" for a quote), as trade.csv's run names are. Writers
// quote with csv_field().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ovallab {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // the file line of each row
  // the file's last line had no newline: a row still being written, or a file cut short. It is
  // not among the rows; cut_line is its line number
  bool cut = false;
  int cut_line = 0;

  bool has(const std::string& column) const;
  // the index of a column; throws naming the file and the column when the header lacks it
  std::size_t col(const std::string& column) const;
  const std::string& text(std::size_t row, std::size_t column) const;
  // a finite number, or one in [lo, hi]
  double number(std::size_t row, std::size_t column) const;
  double number(std::size_t row, std::size_t column, double lo, double hi) const;
  // a whole number in [lo, hi] (read as 64 bits: a larger one is refused, never wrapped)
  std::int64_t integer(std::size_t row, std::size_t column, std::int64_t lo, std::int64_t hi) const;
  // "file:line: column 'name' why"
  [[noreturn]] void fail(std::size_t row, std::size_t column, const std::string& why) const;
  // "file:line: why"
  [[noreturn]] void fail_row(std::size_t row, const std::string& why) const;
};

// Reads a CSV table; `what` says what the file should be in messages (e.g. "a series written by
// ovallab run"). Throws ovallab::Error for a missing, unreadable, empty, binary or ragged file.
CsvTable read_csv(const std::string& path, const std::string& what = "a CSV table");
// The same from text already read (path names it in messages).
CsvTable parse_csv(const std::string& text, const std::string& path, const std::string& what = "a CSV table");

// one cell as a CSV field: quoted when it holds a comma or a quote; a line break becomes a space
// (a row is one line)
std::string csv_field(const std::string& cell);

}  // namespace ovallab
