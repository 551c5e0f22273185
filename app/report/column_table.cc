#include <bipedgen/app/report/column_table.h>

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/input_file.h>
#include <bipedgen/model/input_text.h>

namespace bipedgen::app::report {
namespace {

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    f.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return f;
}

}  // namespace

const std::vector<double>& ColumnTable::At(const std::string& name) const {
  const auto it = columns.find(name);
  if (it == columns.end())
    throw InputError({.what = "a column is missing",
                      .where = source,
                      .expected = "a column named " + name,
                      .got = fmt::format("{} columns without it", names.size()),
                      .hint = "use the analysis.csv that bipedgen analyze or optimize wrote"});
  return it->second;
}

ColumnTable ParseColumnTable(std::string_view text, const std::string& where) {
  ColumnTable t;
  t.source = where;
  std::size_t pos = 0, line_no = 0;
  std::vector<std::vector<double>*> order;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(line);
    if (order.empty()) {
      std::set<std::string> seen;
      for (std::string_view f : fields) {
        const std::string name(Trim(f));
        if (name.empty() || !seen.insert(name).second)
          throw InputError({.what = "bad CSV header",
                            .where = fmt::format("{}:{}", where, line_no),
                            .expected = "unique, non-empty column names",
                            .got = name.empty() ? std::string("an empty name") : "the name " + name + " twice",
                            .hint = "use the analysis.csv that bipedgen wrote"});
        t.names.push_back(name);
      }
      for (const std::string& n : t.names) order.push_back(&t.columns[n]);
      continue;
    }
    if (fields.size() != order.size())
      throw InputError({.what = "a CSV row has the wrong number of fields",
                        .where = fmt::format("{}:{}", where, line_no),
                        .expected = fmt::format("{} fields, as in the header", order.size()),
                        .got = fmt::format("{}", fields.size()),
                        .hint = "the file may be truncated; run the analysis again"});
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string_view f = Trim(fields[i]);
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v))
        throw InputError({.what = "a CSV field is not a finite number",
                          .where = fmt::format("{}:{} column {} ({})", where, line_no, i + 1, t.names[i]),
                          .expected = "a finite decimal number",
                          .got = "'" + std::string(f) + "'",
                          .hint = "use the analysis.csv that bipedgen wrote"});
      order[i]->push_back(v);
    }
  }
  if (order.empty() || t.rows() == 0)
    throw InputError({.what = "the CSV file holds no data",
                      .where = where,
                      .expected = "a header line and at least one row",
                      .got = order.empty() ? "no header" : "a header only",
                      .hint = "run the analysis again"});
  return t;
}

ColumnTable ReadColumnTable(const std::string& path) {
  FileText f = ReadRegularFile(path, kMaxRunFileBytes);
  if (f.problem != FileProblem::kNone)
    throw InputError({.what = "cannot read the file",
                      .where = path,
                      .expected = fmt::format("a readable CSV file of at most {}", DescribeSize(kMaxRunFileBytes)),
                      .got = DescribeFileProblem(f),
                      .hint = "check the path given with --from"});
  return ParseColumnTable(f.text, path);
}

void RequireColumns(const ColumnTable& table, const std::vector<std::string>& required, const std::string& what,
                    const std::string& hint) {
  std::string missing;
  int count = 0;
  for (const std::string& n : required)
    if (!table.Has(n)) {
      if (count < 8) missing += (count ? ", " : "") + n;
      ++count;
    }
  if (count == 0) return;
  throw InputError({.what = "columns are missing",
                    .where = table.source,
                    .expected = what,
                    .got = fmt::format("{} missing: {}{}", count, missing, count > 8 ? ", ..." : ""),
                    .hint = hint});
}

}  // namespace bipedgen::app::report
