#pragma once

#include <string>
#include <vector>

#include "bench/io/atomic_file.h"

namespace deltabench::bench {

/// Splits one CSV line into cells (RFC 4180 quoting). Throws std::runtime_error when a
/// quote is not closed.
std::vector<std::string> CsvSplit(const std::string& line);

/// The complete lines of `text` (a trailing line without '\n' is left out).
std::vector<std::string> CompleteLines(const std::string& text);

/// CSV cell quoting (RFC 4180: quoted when it holds a comma, quote or line break).
std::string CsvQuote(const std::string& text);

/// Buffered CSV output for time series: a header of column names (units in brackets,
/// e.g. "p_WB.x[m]"), then rows of numbers written in their shortest round-trip form
/// (same value, same bytes) plus optional text cells. Loads directly in pandas
/// (`pd.read_csv`) and PlotJuggler. Writes go through a 64 KiB buffer into the file's
/// temporary (a DurableFile): the file takes its name at Commit(), complete; destroyed
/// without Commit() it leaves nothing.
class CsvWriter {
 public:
  /// Creates the temporary of `path`. Throws OutputError naming `path` if it cannot.
  CsvWriter(const std::string& path, std::vector<std::string> columns);
  ~CsvWriter() = default;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one number cell to the current row.
  void Add(double value);
  /// Appends one text cell (CsvQuote).
  void AddText(const std::string& text);
  /// Ends the row; throws std::logic_error if it has the wrong number of cells.
  void EndRow();
  /// Writes the buffer to the temporary. Throws OutputError naming the file.
  void Flush();
  /// Flushes and gives the file its name (DurableFile::Commit). Throws OutputError.
  void Commit();
  /// Drops the file: nothing is left under its name or as a temporary.
  void Discard() noexcept;

  [[nodiscard]] std::size_t columns() const { return columns_.size(); }

 private:
  void Cell();
  DurableFile file_;
  std::vector<std::string> columns_;
  std::string buffer_;
  std::size_t cells_{0};
};

}  // namespace deltabench::bench
