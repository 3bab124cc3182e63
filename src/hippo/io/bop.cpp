#include "hippo/io/bop.h"

#include <cmath>
#include <cstdio>

#include "hippo/io/image_io.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/json_file.h"

namespace hippo {

using nlohmann::json;

namespace {

int KeyToId(const std::string& key, const std::string& where) {
  try {
    size_t used = 0;
    const int id = std::stoi(key, &used);
    if (used == key.size()) return id;
  } catch (const std::exception&) {
  }
  throw InputError(where + ": key '" + key + "' is not an integer id");
}

std::vector<double> Numbers(const json& j, const char* key, size_t n, const std::string& where) {
  auto v = j.at(key).get<std::vector<double>>();
  Require(v.size() == n, where,
          std::string(key) + " has " + std::to_string(v.size()) + " values, expected " +
              std::to_string(n));
  for (double x : v) Require(std::isfinite(x), where, std::string(key) + " holds a non-finite value");
  return v;
}

// A whole number an int holds: nlohmann's get<int>() of 2.7e88 is an
// undefined float-to-int cast (found by fuzzing).
int IntValue(const json& v, const std::string& name, const std::string& where) {
  Require(v.is_number(), where, name + " is not a number");
  const double d = v.get<double>();
  Require(IsWholeInt(d), where, name + " is not a whole number in int range");
  return int(d);
}

int Int(const json& j, const char* key, const std::string& where) { return IntValue(j.at(key), key, where); }

std::array<int, 4> Int4(const json& j, const char* key, const std::string& where) {
  const json& v = j.at(key);
  Require(v.is_array() && v.size() == 4, where, std::string(key) + " must hold 4 numbers");
  std::array<int, 4> out{};
  for (size_t i = 0; i < 4; ++i) out[i] = IntValue(v[i], key, where);
  return out;
}

}  // namespace

Eigen::Isometry3d PoseFromBop(const std::vector<double>& R, const std::vector<double>& t_mm) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[3 * r + c];
    T.translation()[r] = t_mm[r] * 1e-3;
  }
  return T;
}

void PoseToBop(const Eigen::Isometry3d& T, std::vector<double>* R, std::vector<double>* t_mm) {
  R->resize(9);
  t_mm->resize(3);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) (*R)[3 * r + c] = T.linear()(r, c);
    (*t_mm)[r] = T.translation()[r] * 1e3;
  }
}

std::string BopImageName(int im_id, const std::string& ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06d", im_id);
  return buf + ext;
}

std::string BopMaskName(int im_id, int gt_index) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%06d_%06d.png", im_id, gt_index);
  return buf;
}

std::string BopModelName(int obj_id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "obj_%06d.ply", obj_id);
  return buf;
}

FrameMap ReadSceneCamera(const fs::path& path) {
  const json j = ReadJsonFile(path);
  FrameMap out;
  Require(j.is_object(), path.string(), "expected an object keyed by image id");
  for (const auto& item : j.items()) {  // no structured binding: lambdas below capture it
    const std::string key = item.key();
    const json& cam = item.value();
    const std::string where = path.string() + " [" + key + "]";
    const int id = KeyToId(key, path.string());
    WithJsonContext(where, [&] {
      const auto K = Numbers(cam, "cam_K", 9, where);
      BopCamera c;
      for (int i = 0; i < 9; ++i) c.K(i / 3, i % 3) = K[i];
      c.depth_scale = cam.value("depth_scale", 1.0);
      Require(std::isfinite(c.depth_scale) && c.depth_scale > 0, where, "depth_scale must be > 0");
      out[id] = c;
      return 0;
    });
  }
  return out;
}

GtMap ReadSceneGt(const fs::path& path) {
  const json j = ReadJsonFile(path);
  GtMap out;
  Require(j.is_object(), path.string(), "expected an object keyed by image id");
  for (const auto& item : j.items()) {  // no structured binding: lambdas below capture it
    const std::string key = item.key();
    const json& list = item.value();
    const std::string where = path.string() + " [" + key + "]";
    const int id = KeyToId(key, path.string());
    WithJsonContext(where, [&] {
      for (const auto& e : list) {
        BopGt g;
        g.obj_id = Int(e, "obj_id", where);
        g.cam_from_model = PoseFromBop(Numbers(e, "cam_R_m2c", 9, where), Numbers(e, "cam_t_m2c", 3, where));
        out[id].push_back(g);
      }
      return 0;
    });
  }
  return out;
}

GtInfoMap ReadSceneGtInfo(const fs::path& path) {
  const json j = ReadJsonFile(path);
  GtInfoMap out;
  for (const auto& item : j.items()) {  // no structured binding: lambdas below capture it
    const std::string key = item.key();
    const json& list = item.value();
    const std::string where = path.string() + " [" + key + "]";
    const int id = KeyToId(key, path.string());
    WithJsonContext(where, [&] {
      for (const auto& e : list) {
        BopGtInfo g;
        g.bbox_obj = Int4(e, "bbox_obj", where);
        g.bbox_visib = Int4(e, "bbox_visib", where);
        g.px_count_all = Int(e, "px_count_all", where);
        g.px_count_valid = Int(e, "px_count_valid", where);
        g.px_count_visib = Int(e, "px_count_visib", where);
        g.visib_fract = e.at("visib_fract").get<double>();
        out[id].push_back(g);
      }
      return 0;
    });
  }
  return out;
}

std::map<int, ModelInfo> ReadModelsInfo(const fs::path& path) {
  const json j = ReadJsonFile(path);
  std::map<int, ModelInfo> out;
  for (const auto& item : j.items()) {  // no structured binding: lambdas below capture it
    const std::string key = item.key();
    const json& e = item.value();
    const std::string where = path.string() + " [" + key + "]";
    const int id = KeyToId(key, path.string());
    WithJsonContext(where, [&] {
      ModelInfo m;
      m.diameter = e.at("diameter").get<double>() * 1e-3;
      m.min = Eigen::Vector3d(e.at("min_x").get<double>(), e.at("min_y").get<double>(),
                              e.at("min_z").get<double>()) * 1e-3;
      m.size = Eigen::Vector3d(e.at("size_x").get<double>(), e.at("size_y").get<double>(),
                               e.at("size_z").get<double>()) * 1e-3;
      if (e.contains("symmetries_discrete")) {
        for (const auto& s : e.at("symmetries_discrete")) {
          const auto v = s.get<std::vector<double>>();
          Require(v.size() == 16, where, "a discrete symmetry needs 16 values");
          Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) T.linear()(r, c) = v[4 * r + c];
            T.translation()[r] = v[4 * r + 3] * 1e-3;
          }
          m.symmetries_discrete.push_back(T);
        }
      }
      if (e.contains("symmetries_continuous")) {
        for (const auto& s : e.at("symmetries_continuous")) {
          const auto a = s.at("axis").get<std::vector<double>>();
          const auto o = s.at("offset").get<std::vector<double>>();
          Require(a.size() == 3 && o.size() == 3, where, "continuous symmetry needs axis and offset");
          m.symmetries_continuous.emplace_back(Eigen::Vector3d(a[0], a[1], a[2]),
                                               Eigen::Vector3d(o[0], o[1], o[2]) * 1e-3);
        }
      }
      out[id] = m;
      return 0;
    });
  }
  return out;
}

void WriteSceneCamera(const fs::path& path, const FrameMap& cameras) {
  json j = json::object();
  for (const auto& [id, c] : cameras) {
    std::vector<double> K(9);
    for (int i = 0; i < 9; ++i) K[i] = c.K(i / 3, i % 3);
    j[std::to_string(id)] = {{"cam_K", K}, {"depth_scale", c.depth_scale}};
  }
  WriteJsonFile(path, j);
}

void WriteSceneGt(const fs::path& path, const GtMap& gt) {
  json j = json::object();
  for (const auto& [id, list] : gt) {
    json arr = json::array();
    for (const BopGt& g : list) {
      std::vector<double> R, t;
      PoseToBop(g.cam_from_model, &R, &t);
      arr.push_back({{"cam_R_m2c", R}, {"cam_t_m2c", t}, {"obj_id", g.obj_id}});
    }
    j[std::to_string(id)] = arr;
  }
  WriteJsonFile(path, j);
}

void WriteSceneGtInfo(const fs::path& path, const GtInfoMap& info) {
  json j = json::object();
  for (const auto& [id, list] : info) {
    json arr = json::array();
    for (const BopGtInfo& g : list) {
      arr.push_back({{"bbox_obj", g.bbox_obj},
                     {"bbox_visib", g.bbox_visib},
                     {"px_count_all", g.px_count_all},
                     {"px_count_valid", g.px_count_valid},
                     {"px_count_visib", g.px_count_visib},
                     {"visib_fract", g.visib_fract}});
    }
    j[std::to_string(id)] = arr;
  }
  WriteJsonFile(path, j);
}

void WriteModelsInfo(const fs::path& path, const std::map<int, ModelInfo>& info) {
  json j = json::object();
  for (const auto& [id, m] : info) {
    json e = {{"diameter", m.diameter * 1e3}, {"min_x", m.min.x() * 1e3}, {"min_y", m.min.y() * 1e3},
              {"min_z", m.min.z() * 1e3},      {"size_x", m.size.x() * 1e3}, {"size_y", m.size.y() * 1e3},
              {"size_z", m.size.z() * 1e3}};
    for (const auto& T : m.symmetries_discrete) {
      std::vector<double> v(16, 0.0);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) v[4 * r + c] = T.linear()(r, c);
        v[4 * r + 3] = T.translation()[r] * 1e3;
      }
      v[15] = 1;
      e["symmetries_discrete"].push_back(v);
    }
    for (const auto& [axis, offset] : m.symmetries_continuous) {
      e["symmetries_continuous"].push_back(
          {{"axis", {axis.x(), axis.y(), axis.z()}},
           {"offset", {offset.x() * 1e3, offset.y() * 1e3, offset.z() * 1e3}}});
    }
    j[std::to_string(id)] = e;
  }
  WriteJsonFile(path, j);
}

}  // namespace hippo
