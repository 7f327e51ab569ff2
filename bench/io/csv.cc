#include "bench/io/csv.h"

#include <charconv>
#include <stdexcept>

namespace deltabench::bench {

namespace {
constexpr std::size_t kBufferSize = 1 << 16;
}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns)
    : file_(path), columns_(std::move(columns)) {
  buffer_.reserve(kBufferSize + 4096);
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) buffer_ += ',';
    buffer_ += columns_[i];
  }
  buffer_ += '\n';
}

void CsvWriter::Cell() {
  if (cells_ > 0) buffer_ += ',';
  ++cells_;
}

void CsvWriter::Add(double value) {
  Cell();
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  buffer_.append(buf, res.ptr);
}

std::string CsvQuote(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void CsvWriter::AddText(const std::string& text) {
  Cell();
  buffer_ += CsvQuote(text);
}

void CsvWriter::EndRow() {
  if (cells_ != columns_.size()) {
    throw std::logic_error("csv row with " + std::to_string(cells_) + " cells, expected " +
                           std::to_string(columns_.size()));
  }
  buffer_ += '\n';
  cells_ = 0;
  if (buffer_.size() >= kBufferSize) Flush();
}

void CsvWriter::Flush() {
  if (buffer_.empty()) return;
  file_.Write(buffer_);
  buffer_.clear();
}

void CsvWriter::Commit() {
  Flush();
  file_.Commit();
}

void CsvWriter::Discard() noexcept {
  buffer_.clear();
  file_.Discard();
}

std::vector<std::string> CompleteLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

std::vector<std::string> CsvSplit(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  if (quoted) throw std::runtime_error("unterminated quote in CSV line");
  cells.push_back(cell);
  return cells;
}

}  // namespace deltabench::bench
