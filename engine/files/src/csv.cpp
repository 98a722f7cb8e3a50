#include "ovallab/files/csv.h"

#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {
namespace {

// the cells of one line; false when a quote is left open
bool split(const std::string& line, std::vector<std::string>& cells) {
  cells.clear();
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (quoted) {
      if (ch != '"') cur += ch;
      else if (k + 1 < line.size() && line[k + 1] == '"') cur += '"', ++k;
      else quoted = false;
    } else if (ch == '"' && cur.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (ch == ',') {
      cells.push_back(std::move(cur));
      cur.clear();
      was_quoted = false;
    } else {
      cur += ch;
    }
  }
  cells.push_back(std::move(cur));
  return !quoted;
}

std::string shown(const std::string& cell) {
  std::string s;
  for (char c : cell.substr(0, 40)) s += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
  return "'" + s + (cell.size() > 40 ? "...'" : "'");
}

}  // namespace

bool CsvTable::has(const std::string& column) const {
  for (const auto& h : header)
    if (h == column) return true;
  return false;
}

std::size_t CsvTable::col(const std::string& column) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == column) return k;
  throw Error(path + ":1: no column '" + column + "' in the header (written by another version of ovallab, or not " +
              "the file it should be)");
}

const std::string& CsvTable::text(std::size_t r, std::size_t c) const { return rows[r][c]; }

void CsvTable::fail(std::size_t r, std::size_t c, const std::string& why) const {
  throw Error(path + ":" + std::to_string(lines[r]) + ": column '" + header[c] + "' " + why);
}

void CsvTable::fail_row(std::size_t r, const std::string& why) const {
  throw Error(path + ":" + std::to_string(lines[r]) + ": " + why);
}

double CsvTable::number(std::size_t r, std::size_t c) const {
  const std::string& cell = rows[r][c];
  double v = 0;
  const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || res.ec != std::errc() || res.ptr != cell.data() + cell.size() || !std::isfinite(v))
    fail(r, c, "= " + shown(cell) + " is not a finite number");
  return v;
}

double CsvTable::number(std::size_t r, std::size_t c, double lo, double hi) const {
  const double v = number(r, c);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream m;
    m << "= " << v << " is out of range; allowed ";
    if (hi == std::numeric_limits<double>::max()) m << ">= " << lo;
    else m << lo << " .. " << hi;
    fail(r, c, m.str());
  }
  return v;
}

std::int64_t CsvTable::integer(std::size_t r, std::size_t c, std::int64_t lo, std::int64_t hi) const {
  const std::string& cell = rows[r][c];
  std::int64_t v = 0;
  const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || res.ec != std::errc() || res.ptr != cell.data() + cell.size() || v < lo || v > hi)
    fail(r, c, "= " + shown(cell) + " is not a whole number in " + std::to_string(lo) + " .. " + std::to_string(hi));
  return v;
}

CsvTable parse_csv(const std::string& text, const std::string& path, const std::string& what) {
  if (text.empty()) throw Error(path + " is empty; it should be " + what);
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw Error(path + " is not a text file (a NUL byte at offset " + std::to_string(nul) + "); it should be " + what);
  CsvTable t;
  t.path = path;
  std::size_t at = 0;
  int no = 0;
  std::vector<std::string> cells;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    const bool whole = end != std::string::npos;
    if (!whole) end = text.size();
    std::string line = text.substr(at, end - at);
    at = end + 1;
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!whole && no > 1) {  // a row still being written, or cut: not a row
      t.cut = true;
      t.cut_line = no;
      break;
    }
    const std::string where = path + ":" + std::to_string(no) + ": ";
    if (line.empty()) throw Error(where + "an empty line (a damaged file; it should be " + what + ")");
    if (!split(line, cells)) throw Error(where + "a quote is not closed (a damaged file)");
    if (no == 1) {
      t.header = cells;
      continue;
    }
    if (cells.size() != t.header.size())
      throw Error(where + std::to_string(cells.size()) + " values where the header has " + std::to_string(t.header.size()) +
                  " (a damaged or cut row)");
    t.rows.push_back(cells);
    t.lines.push_back(no);
  }
  return t;
}

CsvTable read_csv(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw Error("cannot open '" + path + "': it does not exist (it should be " + what + ")");
  if (!S_ISREG(st.st_mode)) throw Error("'" + path + "' is not a file but a " + (S_ISDIR(st.st_mode) ? "directory" : "special file") +
                                        " (it should be " + what + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "': check its permissions");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_csv(text, path, what);
}

std::string csv_field(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string o = "\"";
  for (char c : cell) o += c == '"' ? std::string("\"\"") : c == '\n' || c == '\r' ? std::string(" ") : std::string(1, c);
  return o + "\"";
}

}  // namespace ovallab
