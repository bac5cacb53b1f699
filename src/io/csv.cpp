#include "midhmi/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"

namespace midhmi::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string() + ": cannot open file");
  std::stringstream s;
  s << f.rdbuf();
  if (f.bad()) throw InputError(path.string() + ": read error");
  return parse(s.str(), path.string());
}

CsvTable CsvTable::parse(std::string_view text, std::string source) {
  CsvTable t;
  t.source_ = std::move(source);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split(line);
    if (!have_header) {
      for (const auto& name : fields) {
        if (name.empty()) throw InputError(t.source_ + ":" + std::to_string(line_no) + ": empty column name in header");
        for (const auto& seen : t.header_) {
          if (seen == name)
            throw InputError(t.source_ + ":" + std::to_string(line_no) + ": duplicate column '" + std::string(name) + "'");
        }
        t.header_.emplace_back(name);
      }
      have_header = true;
      continue;
    }
    const std::string where = t.source_ + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != t.header_.size()) {
      throw InputError(where + "has " + std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(t.header_.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = fields[c];
      const std::string col = "column '" + t.header_[c] + "': ";
      if (f.empty()) throw InputError(where + col + "missing value");
      double v = 0;
      const char* first = f.data();
      if (*first == '+') ++first;
      auto [p, ec] = std::from_chars(first, f.data() + f.size(), v);
      if (ec == std::errc::result_out_of_range) throw InputError(where + col + "'" + std::string(f) + "' is out of range");
      if (ec != std::errc() || p != f.data() + f.size())
        throw InputError(where + col + "'" + std::string(f) + "' is not a number");
      if (!std::isfinite(v)) throw InputError(where + col + "'" + std::string(f) + "' is not finite");
      t.values_.push_back(v);
    }
    t.line_of_row_.push_back(line_no);
  }
  if (!have_header) throw InputError(t.source_ + ": no header line");
  return t;
}

bool CsvTable::has_column(std::string_view name) const noexcept {
  for (const auto& h : header_) {
    if (h == name) return true;
  }
  return false;
}

std::size_t CsvTable::column_index(std::string_view name) const {
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c] == name) return c;
  }
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
  throw InputError(source_ + ": missing column '" + std::string(name) + "' (columns: " + have + ")");
}

std::vector<double> CsvTable::column(std::string_view name) const {
  const std::size_t c = column_index(name);
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = value(r, c);
  return out;
}

void CsvTable::require_increasing(std::string_view name) const {
  const std::size_t c = column_index(name);
  for (std::size_t r = 1; r < rows(); ++r) {
    if (!(value(r, c) > value(r - 1, c))) {
      std::ostringstream os;
      os.precision(10);
      os << source_ << ":" << line_of(r) << ": column '" << name << "': " << value(r, c)
         << " does not increase (previous line " << line_of(r - 1) << ": " << value(r - 1, c) << ")";
      throw InputError(os.str());
    }
  }
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> header) : out_(out), cols_(header.size()) {
  for (std::size_t c = 0; c < header.size(); ++c) out_ << (c ? "," : "") << header[c];
  out_ << "\n";
}

void CsvWriter::row(std::span<const double> values) {
  line_.clear();
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (c) line_ += ',';
    append_number(line_, values[c]);
  }
  line_ += '\n';
  out_.write(line_.data(), std::streamsize(line_.size()));
}

}  // namespace midhmi::io
