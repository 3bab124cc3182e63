#include "hippo/io/results_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "hippo/io/bop.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

double ParseNumber(const std::string& tok, const std::string& where, const char* field) {
  const char* b = tok.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(b, &end);
  while (end && *end == ' ') ++end;
  Require(end != b && *end == '\0' && errno == 0 && std::isfinite(v), where,
          std::string("field '") + field + "' is not a number: '" + tok + "'");
  return v;
}

// An id is a whole number an int holds (found by fuzzing: 3e45 was cast).
int ParseId(const std::string& tok, const std::string& where, const char* field) {
  const double v = ParseNumber(tok, where, field);
  Require(IsWholeInt(v), where,
          std::string("field '") + field + "' is not a whole number in int range: '" + tok + "'");
  return int(v);
}

std::vector<double> ParseNumbers(const std::string& field, size_t n, const std::string& where,
                                 const char* name) {
  std::vector<double> v;
  std::istringstream in(field);
  std::string tok;
  while (in >> tok) v.push_back(ParseNumber(tok, where, name));
  Require(v.size() == n, where,
          std::string("field '") + name + "' has " + std::to_string(v.size()) +
              " numbers, expected " + std::to_string(n));
  return v;
}

}  // namespace

std::vector<PoseResult> ReadResultsCsv(const fs::path& path) {
  std::istringstream in(ReadTextFile(path));
  std::string line;
  std::vector<PoseResult> out;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line_no == 1 && line.rfind("scene_id", 0) == 0) continue;  // header
    const std::string where = path.string() + ":" + std::to_string(line_no);
    const auto f = Split(line, ',');
    Require(f.size() == 7, where,
            "expected 7 fields (scene_id,im_id,obj_id,score,R,t,time), got " + std::to_string(f.size()));
    PoseResult r;
    r.scene_id = ParseId(f[0], where, "scene_id");
    r.im_id = ParseId(f[1], where, "im_id");
    r.obj_id = ParseId(f[2], where, "obj_id");
    r.score = ParseNumber(f[3], where, "score");
    r.cam_from_obj = PoseFromBop(ParseNumbers(f[4], 9, where, "R"), ParseNumbers(f[5], 3, where, "t"));
    r.time_s = ParseNumber(f[6], where, "time");
    out.push_back(r);
  }
  return out;
}

void WriteResultsCsv(const fs::path& path, const std::vector<PoseResult>& results) {
  std::ostringstream o;
  o.precision(17);
  o << "scene_id,im_id,obj_id,score,R,t,time\n";
  for (const PoseResult& r : results) {
    Require(r.cam_from_obj.matrix().allFinite(), path.string(),
            "pose of image " + std::to_string(r.im_id) + " is not finite");
    std::vector<double> R, t;
    PoseToBop(r.cam_from_obj, &R, &t);
    o << r.scene_id << ',' << r.im_id << ',' << r.obj_id << ',' << r.score << ',';
    for (int i = 0; i < 9; ++i) o << (i ? " " : "") << R[i];
    o << ',';
    for (int i = 0; i < 3; ++i) o << (i ? " " : "") << t[i];
    o << ',' << r.time_s << '\n';
  }
  WriteFileAtomic(path, o.str());
}

}  // namespace hippo
