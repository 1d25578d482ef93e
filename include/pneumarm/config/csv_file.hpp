#pragma once
// CSV text (RFC 4180: comma-separated, fields may be double-quoted, a quote doubled inside
// a quoted field, line breaks inside quotes) split into records by libcsv in strict mode,
// each record with the line of the file it starts on, for messages that name it. Every
// CSV file pneumarm reads passes through here: run logs, the paper's Table 3, the
// exchange timing of the emulator, a sweep's results.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pneumarm::config {

struct CsvRecord {
  int line = 0;                    // 1-based line of the text the record starts on
  std::string text;                // the record as written, without its line break
  std::vector<std::string> cells;  // its fields, unquoted; spaces and tabs around an
                                   // unquoted field are dropped
};

struct CsvOptions {
  // a line starting with '#' outside a quoted field is a comment, not a record
  bool comments = false;
};

// the records of `text`, in order; empty lines are not records. A line break may be LF
// or CRLF. Throws InputError "<origin>: line N: ..." for malformed quoting (a quote inside
// an unquoted field, text after a closing quote, a quoted field left open at the end).
std::vector<CsvRecord> ParseCsv(std::string_view text, const std::string& origin,
                                const CsvOptions& options = {});

// the number a whole cell spells in decimal or scientific notation (an optional leading
// '+' or '-'; "inf" and "nan" too, as written by printf): nullopt when the cell is empty,
// has anything around the number, or is out of the range of a double
std::optional<double> ParseNumber(std::string_view cell);

}  // namespace pneumarm::config
