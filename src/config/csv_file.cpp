#include "pneumarm/config/csv_file.hpp"

#include <csv.h>

#include <charconv>
#include <memory>
#include <system_error>

#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

// what the callbacks of one parse collect
struct Collector {
  std::vector<CsvRecord> records;
  std::vector<std::string> cells;  // of the record being read
};

void OnField(void* data, std::size_t size, void* collector) {
  auto* c = static_cast<Collector*>(collector);
  c->cells.emplace_back(data ? static_cast<const char*>(data) : "", data ? size : 0);
}

void OnRecordEnd(int /*terminator*/, void* collector) {
  auto* c = static_cast<Collector*>(collector);
  CsvRecord r;
  r.cells = std::move(c->cells);
  c->cells.clear();
  c->records.push_back(std::move(r));
}

struct ParserDeleter {
  void operator()(csv_parser* p) const {
    csv_free(p);
    delete p;
  }
};

std::string_view WithoutLineBreak(std::string_view line) {
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

// the records from `first` on ended in the lines read since `line`, whose text is
// `text` (more than one only where a bare carriage return ends a record mid-line)
void Label(std::vector<CsvRecord>& records, std::size_t first, int line,
           const std::string& text) {
  for (std::size_t i = first; i < records.size(); ++i) {
    records[i].line = line;
    records[i].text = std::string(WithoutLineBreak(text));
  }
}

}  // namespace

std::vector<CsvRecord> ParseCsv(std::string_view text, const std::string& origin,
                                const CsvOptions& options) {
  std::unique_ptr<csv_parser, ParserDeleter> parser(new csv_parser);
  if (csv_init(parser.get(), CSV_STRICT | CSV_STRICT_FINI) != 0) {
    delete parser.release();
    throw InputError(origin + ": cannot start the CSV parser");
  }
  Collector c;
  const auto fail = [&](int line, const std::string& what) {
    throw InputError(origin + ": line " + std::to_string(line) + ": " + what);
  };
  // fed one line at a time, so that each record knows the line it starts on
  int line_no = 0;
  int record_line = 0;      // where the record being read started (0: none open)
  std::string record_text;  // its lines so far
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t newline = text.find('\n', begin);
    const std::size_t end = newline == std::string_view::npos ? text.size() : newline + 1;
    const std::string_view line = text.substr(begin, end - begin);
    begin = end;
    ++line_no;
    if (record_line == 0) {
      // a line of nothing but spaces or tabs is empty too
      if (WithoutLineBreak(line).find_first_not_of(" \t") == std::string_view::npos) continue;
      if (options.comments && line.front() == '#') continue;
      record_line = line_no;
      record_text.clear();
    }
    record_text += line;
    const std::size_t before = c.records.size();
    if (csv_parse(parser.get(), line.data(), line.size(), OnField, OnRecordEnd, &c) != line.size()) {
      fail(line_no, std::string("not valid CSV (") + csv_strerror(csv_error(parser.get())) +
                        "; a quote may only open or close a field, and is doubled inside one)");
    }
    if (c.records.size() > before) {
      Label(c.records, before, record_line, record_text);
      record_line = 0;
    }
  }
  const std::size_t before = c.records.size();
  if (csv_fini(parser.get(), OnField, OnRecordEnd, &c) != 0) {
    fail(record_line ? record_line : line_no,
         std::string("not valid CSV (") + csv_strerror(csv_error(parser.get())) +
             ": a quoted field is not closed)");
  }
  if (c.records.size() > before) Label(c.records, before, record_line, record_text);
  return std::move(c.records);
}

std::optional<double> ParseNumber(std::string_view cell) {
  if (cell.size() > 1 && cell.front() == '+' && cell[1] != '-' && cell[1] != '+') {
    cell.remove_prefix(1);
  }
  if (cell.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (ec != std::errc() || end != cell.data() + cell.size()) return std::nullopt;
  return value;
}

}  // namespace pneumarm::config
