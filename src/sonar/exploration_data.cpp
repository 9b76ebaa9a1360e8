#include "yamabico_rl/sonar/exploration_data.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/sonar/sonar_state.h"

namespace yamabico_rl {
namespace sonar {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool parseValue(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto res = std::from_chars(b, e, v);
  return res.ec == std::errc() && res.ptr == e;
}

std::string formatDouble(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace

SampleMatrix readSonarCsv(const std::string& path, bool* cut_short) {
  if (cut_short) *cut_short = false;
  std::ifstream in(path);
  if (!in) throw DataError("data '" + path + "': cannot open the file (does it exist?)");
  std::string line;
  std::size_t line_no = 0;
  std::vector<int> columns;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw DataError("data '" + path + "': the file is empty (expected a header d0,...,d6)");
  const auto header = splitCsv(line);
  width = header.size();
  for (int i = 0; i < kFrontSonars; ++i) {
    const std::string name = "d" + std::to_string(i);
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) columns.push_back(static_cast<int>(c));
  }
  if (static_cast<int>(columns.size()) != kFrontSonars) {
    double probe;
    if (!header.empty() && parseValue(header[0], probe))
      throw DataError("data '" + path + "': line 1 is numbers, expected a header row d0,...,d6");
    if (header.size() != static_cast<std::size_t>(kFrontSonars))
      throw DataError("data '" + path + "': the header names no columns d0 .. d6 and has " +
                      std::to_string(header.size()) + " columns instead of 7");
    columns.clear();
    for (int i = 0; i < kFrontSonars; ++i) columns.push_back(i);
  }

  std::vector<double> values;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    // getline sets eof when the file ends without a newline: a recording cut short mid-row. A cut
    // inside the last number can still parse ("0.", "4.9"), so with cut_short the line is left out
    // whether or not it parses.
    const bool unterminated = in.eof();
    if (unterminated && cut_short) {
      *cut_short = true;
      break;
    }
    const char* hint = unterminated ? " (the last line, without a newline: cut short?)" : "";
    const auto fields = splitCsv(line);
    if (fields.size() != width)
      throw DataError("data '" + path + "': line " + std::to_string(line_no) + " has " +
                      std::to_string(fields.size()) + " fields, the header has " + std::to_string(width) + hint);
    for (int i = 0; i < kFrontSonars; ++i) {
      double v;
      const std::string& f = fields[static_cast<std::size_t>(columns[i])];
      if (!parseValue(f, v))
        throw DataError("data '" + path + "': line " + std::to_string(line_no) + ", column d" + std::to_string(i) +
                        ": '" + f + "' is not a number" + hint);
      values.push_back(v);
    }
    ++rows;
  }
  if (in.bad()) throw DataError("data '" + path + "': read error");
  SampleMatrix m(static_cast<Eigen::Index>(rows), kFrontSonars);
  for (std::size_t r = 0; r < rows; ++r)
    for (int c = 0; c < kFrontSonars; ++c) m(static_cast<Eigen::Index>(r), c) = values[r * kFrontSonars + c];
  return m;
}

std::string sonarCsvHeader(int columns) {
  std::string header;
  for (int i = 0; i < columns; ++i) header += (i ? ",d" : "d") + std::to_string(i);
  return header;
}

void writeSonarCsv(const std::string& path, const SampleMatrix& ranges) {
  if (ranges.cols() != kFrontSonars) throw DataError("data '" + path + "': expected 7 columns to write");
  std::string out = sonarCsvHeader(kFrontSonars) + "\n";
  out.reserve(static_cast<std::size_t>(ranges.rows()) * 7 * 8 + out.size());
  for (Eigen::Index r = 0; r < ranges.rows(); ++r) {
    for (int c = 0; c < kFrontSonars; ++c) {
      if (c) out += ',';
      out += formatDouble(ranges(r, c));
    }
    out += '\n';
  }
  try {
    writeFileAtomically(path, out);
  } catch (const std::runtime_error& e) {
    throw DataError(e.what());
  }
}

FarZoneSamples selectFarZone(const SampleMatrix& ranges, double near_threshold, double max_range) {
  if (ranges.cols() != kFrontSonars) throw DataError("exploration data: expected 7 columns");
  FarZoneSamples out;
  out.rows = static_cast<std::uint64_t>(ranges.rows());
  std::vector<Readings> kept;
  kept.reserve(static_cast<std::size_t>(ranges.rows()));
  for (Eigen::Index r = 0; r < ranges.rows(); ++r) {
    const Readings rd = applyReadingRules(ranges.row(r).data(), near_threshold, max_range);
    if (rd.invalid) {
      ++out.invalid;
    } else if (rd.occupied) {
      ++out.near;
    } else {
      if (rd.clamped) ++out.clamped;
      kept.push_back(rd);
    }
  }
  out.normalised.resize(static_cast<Eigen::Index>(kept.size()), kFrontSonars);
  for (std::size_t i = 0; i < kept.size(); ++i)
    for (int c = 0; c < kFrontSonars; ++c) out.normalised(static_cast<Eigen::Index>(i), c) = kept[i].used[c] / max_range;
  return out;
}

namespace {
std::string errorText(int err) { return err ? std::strerror(err) : "unknown error"; }
}  // namespace

ExplorationRecorder::ExplorationRecorder(const std::string& path, int columns, Open mode, int digits)
    : path_(path), columns_(columns), digits_(digits) {
  if (columns < 1) throw DataError("recording '" + path + "': at least one column");
  const std::string header = sonarCsvHeader(columns);
  std::string text;  // an existing recording's bytes (some MB at most)
  struct stat st {};
  if (mode == Open::kContinue && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {  // (not /dev/full)
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    if (st.st_size > 0) os << in.rdbuf();
    text = os.str();
    if (text.size() != static_cast<std::size_t>(st.st_size)) {
      throw DataError("recording '" + path + "' exists but cannot be read (" + std::to_string(text.size()) + " of " +
                      std::to_string(st.st_size) + " bytes): it is not emptied; name another file");
    }
  }
  if (!text.empty()) {
    const std::size_t last_nl = text.rfind('\n');
    const std::uint64_t last_row_end = last_nl == std::string::npos ? 0 : last_nl + 1;
    const auto newlines = static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
    std::string first_line = text.substr(0, std::min<std::size_t>(text.find('\n'), 4096));
    if (!first_line.empty() && first_line.back() == '\r') first_line.pop_back();
    if (newlines == 0 || first_line != header) {
      throw DataError("recording '" + path + "' exists and is not a recording of " + std::to_string(columns) +
                      " sonars (its first line is '" + first_line.substr(0, 80) + "', expected '" + header +
                      "'): name another file or move this one away");
    }
    if (last_row_end < text.size()) {
      if (::truncate(path.c_str(), static_cast<off_t>(last_row_end)) != 0) {
        throw DataError("cannot cut the incomplete last row of '" + path + "': " + errorText(errno));
      }
      trimmed_ = text.size() - last_row_end;
    }
    committed_ = last_row_end;
    rows_before_ = newlines - 1;
    errno = 0;
    out_.open(path, std::ios::app | std::ios::binary);
    if (!out_) throw DataError("cannot write '" + path + "': " + errorText(errno));
    return;
  }
  errno = 0;
  out_.open(path, std::ios::trunc | std::ios::binary);
  if (!out_) throw DataError("cannot write '" + path + "': " + errorText(errno));
  const std::string first = header + "\n";
  errno = 0;
  out_.write(first.data(), static_cast<std::streamsize>(first.size()));
  out_.flush();
  const int err = errno;
  if (!out_) {
    out_.close();
    if (::truncate(path.c_str(), 0) != 0) { /* a device such as /dev/full: nothing to cut */ }
    throw DataError("cannot write '" + path + "': " + errorText(err));
  }
  committed_ = first.size();
}

void ExplorationRecorder::writeRow(const std::string& row) {
  errno = 0;
  out_.write(row.data(), static_cast<std::streamsize>(row.size()));
  out_.flush();
  const int err = errno;
  if (out_) {
    committed_ += row.size();
    return;
  }
  out_.close();  // (it may write the buffered part of the row again: the truncate below removes it)
  const bool cut = ::truncate(path_.c_str(), static_cast<off_t>(committed_)) == 0;
  throw DataError("writing '" + path_ + "' failed (" + errorText(err) + ") after " +
                  std::to_string(rows_before_ + rows_) + " rows; " +
                  (cut ? "the file holds those rows" : "the file may end in an incomplete row"));
}

template <class T>
void ExplorationRecorder::appendRow(const T* values) {
  if (!out_.is_open()) throw DataError("recording '" + path_ + "' is closed after a failed write");
  std::string row;
  char buf[48];
  for (int i = 0; i < columns_; ++i) {
    if (i) row += ',';
    if (digits_ > 0) {
      const int n = std::snprintf(buf, sizeof(buf), "%.*g", digits_, static_cast<double>(values[i]));
      row.append(buf, static_cast<std::size_t>(std::max(0, n)));
    } else {
      const auto res = std::to_chars(buf, buf + sizeof(buf), values[i]);
      row.append(buf, res.ptr);
    }
  }
  row += '\n';
  writeRow(row);
  ++rows_;
}

void ExplorationRecorder::append(const double* values) { appendRow(values); }
void ExplorationRecorder::append(const float* values) { appendRow(values); }

}  // namespace sonar
}  // namespace yamabico_rl
