// A CSV file of named numeric columns, as bipedgen writes them (analysis.csv):
// one header line of names, then one row of numbers per sample. The report
// reads a run's results through it, whether the run was done in this process
// or earlier, so the page always shows the numbers the files hold.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace bipedgen::app::report {

struct ColumnTable {
  std::vector<std::string> names;                      // header order
  std::map<std::string, std::vector<double>> columns;  // by name, rows() values each
  std::string source;                                  // file (or description) it came from

  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.begin()->second.size(); }
  bool Has(const std::string& name) const { return columns.count(name) != 0; }
  // Throws InputError naming the table and the column when it is missing.
  const std::vector<double>& At(const std::string& name) const;
};

// Parses CSV text: a header of unique names, every row the same number of
// fields, every field a finite number. where names the text in messages.
// Throws InputError on any violation (line and column in the message).
ColumnTable ParseColumnTable(std::string_view text, const std::string& where);

// Reads and parses a file; InputError if it cannot be read.
ColumnTable ReadColumnTable(const std::string& path);

// Throws InputError listing every name of required the table lacks; what says
// which kind of file was expected (for example "bipedgen analyze's analysis.csv"),
// hint which command writes it.
void RequireColumns(const ColumnTable& table, const std::vector<std::string>& required, const std::string& what,
                    const std::string& hint = "use the files of a bipedgen analyze or optimize run of this version");

}  // namespace bipedgen::app::report
