#include "hippo/report/view3d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hippo/util/files.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

std::string Base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[v & 63] : '=';
  }
  return out;
}

// A typed array for the page, {type, count, data: base64 of little-endian
// values}: a tenth of the size of decimal text for the 60k-vertex meshes, and
// the page wraps it in a typed array without parsing numbers. Little-endian
// because every browser's typed arrays are (no big-endian browser exists).
nlohmann::json TypedArray(const std::string& type, int bytes_per_value,
                          const std::vector<int64_t>& values) {
  std::string bytes;
  bytes.reserve(values.size() * bytes_per_value);
  for (int64_t v : values)
    for (int b = 0; b < bytes_per_value; ++b) bytes += char(uint8_t(uint64_t(v) >> (8 * b)));
  return {{"type", type}, {"count", values.size()}, {"data", Base64(bytes)}};
}

// Metres to integer tenths of a millimetre, the data's unit for positions.
int64_t Tenth(double metres) { return std::llround(metres * 1e4); }

int64_t Byte(double unit) {
  return std::isfinite(unit) ? std::llround(std::clamp(unit, 0.0, 1.0) * 255.0) : 0;
}

nlohmann::json Positions(const std::vector<Eigen::Vector3d>& points) {
  std::vector<int64_t> v;
  v.reserve(3 * points.size());
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) v.push_back(Tenth(p[k]));
  const bool small =
      std::all_of(v.begin(), v.end(), [](int64_t x) { return std::abs(x) <= 32767; });
  return small ? TypedArray("i16", 2, v) : TypedArray("i32", 4, v);
}

std::string Thousands(size_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(size_t(i), ",");
  return s;
}

// The legend's colours are the script's: trajectory by time, keyframes, start
// frame, and the confidence ramp (report.cpp's Ramp at its five stops).
const char* kStyle = R"CSS(
html,body{margin:0;height:100%;overflow:hidden;font-family:sans-serif}
#head{box-sizing:border-box;height:var(--head);padding:5px 10px;font-size:12px;line-height:1.45;
  color:#333;background:#fff;border-bottom:1px solid #ccc;overflow:hidden;white-space:nowrap}
#view{position:absolute;top:var(--head);left:0;right:0;bottom:0;background:#eef0f3}
.key{display:inline-block;width:22px;height:9px;border-radius:2px;margin:0 4px 0 10px}
.key:first-child{margin-left:0}
.time{background:linear-gradient(90deg,#9ecae1,#08519c)}.kf{background:#f07f13}
.start{background:#12a150}
.key.ramp{margin-left:8px;background:linear-gradient(90deg,#450054,#3b528c,#21918c,#5ec961,#fce824)}
#error{color:#b00020;font-weight:bold}#ramp{display:none}
label,button{margin-left:12px}button{font-size:11px;padding:0 6px}
input{margin:0 4px 0 0;height:12px;vertical-align:-2px}
)CSS";

// The page's script: reads HIPPO_VIEW3D, builds the scene, renders on demand
// (on load and whenever the controls move) so an idle report costs no CPU and
// a headless browser's screenshot sees a finished frame.
const char* kScript = R"JS(
(function () {
  'use strict';
  function decode(a) {
    var T = {u8: Uint8Array, i16: Int16Array, u16: Uint16Array, i32: Int32Array,
             u32: Uint32Array}[a.type];
    var s = atob(a.data);
    if (!T || s.length !== a.count * T.BYTES_PER_ELEMENT)
      throw new Error('a broken array in view3d_data.js');
    var bytes = new Uint8Array(s.length);
    for (var i = 0; i < s.length; ++i) bytes[i] = s.charCodeAt(i);
    return new T(bytes.buffer);
  }
  var M = 1e-4;  // data positions are tenths of a millimetre
  function vec(a, i) {
    return new THREE.Vector3(a[3 * i] * M, a[3 * i + 1] * M, a[3 * i + 2] * M);
  }

  // report.cpp's Ramp (dark blue, green, yellow): low to high confidence.
  var stops = [[0.27, 0.00, 0.33], [0.23, 0.32, 0.55], [0.13, 0.57, 0.55], [0.37, 0.79, 0.38],
               [0.99, 0.91, 0.14]];
  function ramp(t, out, o) {
    t = Math.min(1, Math.max(0, t)) * 4;
    var i = Math.min(3, Math.floor(t)), f = t - i;
    for (var k = 0; k < 3; ++k) out[o + k] = stops[i][k] + f * (stops[i + 1][k] - stops[i][k]);
  }

  function build(D) {
    var scene = new THREE.Scene();
    var frame = [], meshPoints = [];  // what the first view and the close-up have to show
    var centre = new THREE.Vector3(), size = 0;

    if (D.mesh) {
      var p = decode(D.mesh.position), n = p.length / 3;
      var pos = new Float32Array(p.length);
      for (var i = 0; i < p.length; ++i) pos[i] = p[i] * M;
      var geom = new THREE.BufferGeometry();
      geom.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      geom.setIndex(new THREE.BufferAttribute(decode(D.mesh.index), 1));
      geom.computeVertexNormals();
      var rgb = new Float32Array(3 * n);
      if (D.mesh.color) {
        var c8 = decode(D.mesh.color);
        for (var i = 0; i < 3 * n; ++i) rgb[i] = c8[i] / 255;
      } else {
        rgb.fill(0.7);
      }
      var colour = new THREE.BufferAttribute(rgb.slice(), 3);
      geom.setAttribute('color', colour);
      // Both sides lit: a reconstructed mesh's faces need not be consistently oriented.
      var material = new THREE.MeshLambertMaterial({vertexColors: THREE.VertexColors,
                                                    side: THREE.DoubleSide});
      scene.add(new THREE.Mesh(geom, material));
      geom.computeBoundingSphere();
      centre.copy(geom.boundingSphere.center);
      size = geom.boundingSphere.radius;
      var step = Math.max(1, Math.floor(n / 4000));
      for (var i = 0; i < n; i += step) meshPoints.push(vec(p, i));
      frame = meshPoints.slice();

      var toggle = document.getElementById('confidence');
      if (toggle && D.mesh.confidence) {
        var conf = decode(D.mesh.confidence), ramped = new Float32Array(3 * n);
        for (var i = 0; i < n; ++i) ramp(conf[i] / 255, ramped, 3 * i);
        toggle.onchange = function () {
          colour.array.set(toggle.checked ? ramped : rgb);
          colour.needsUpdate = true;
          document.getElementById('ramp').style.display = toggle.checked ? 'inline' : 'none';
          render();
        };
        // A reload keeps the box ticked (and #confidence ticks it): apply it
        // now; the first render() below draws it.
        if (toggle.checked || location.hash === '#confidence') {
          toggle.checked = true;
          colour.array.set(ramped);
          document.getElementById('ramp').style.display = 'inline';
        }
      }
    }

    var T = D.trajectory, c = T.centre, count = c.length / 3;
    var cams = [];
    for (var i = 0; i < count; ++i) cams.push(vec(c, i));
    if (!D.mesh) {
      cams.forEach(function (q) { centre.add(q); });
      centre.divideScalar(Math.max(1, count));
    }
    // Frustums scale with the camera's distance to the object, so they read at any scene size.
    var dists = cams.map(function (q) { return q.distanceTo(centre); });
    dists.sort(function (a, b) { return a - b; });
    var reach = dists.length ? dists[dists.length >> 1] : 0;
    if (!(reach > 0)) reach = Math.max(size, 0.1) * 4;
    if (!(size > 0)) size = 0.1 * reach;
    cams.forEach(function (q) { frame.push(q); });

    if (count > 0) {
      // The trajectory from light to dark blue over time, broken where frames had no pose.
      var gap = {};
      T.gap_before.forEach(function (i) { gap[i] = true; });
      var lp = [], lc = [];
      var colourAt = function (i) {
        var t = count > 1 ? i / (count - 1) : 0;
        return [0.62 + t * (0.03 - 0.62), 0.79 + t * (0.32 - 0.79), 0.88 + t * (0.61 - 0.88)];
      };
      for (var i = 1; i < count; ++i) {
        if (gap[i]) continue;
        lp.push(cams[i - 1].x, cams[i - 1].y, cams[i - 1].z, cams[i].x, cams[i].y, cams[i].z);
        lc.push.apply(lc, colourAt(i - 1).concat(colourAt(i)));
      }
      var lineGeom = new THREE.BufferGeometry();
      lineGeom.setAttribute('position', new THREE.Float32BufferAttribute(lp, 3));
      lineGeom.setAttribute('color', new THREE.Float32BufferAttribute(lc, 3));
      var byTime = {vertexColors: THREE.VertexColors};
      scene.add(new THREE.LineSegments(lineGeom, new THREE.LineBasicMaterial(byTime)));
      var dotGeom = new THREE.BufferGeometry(), dc = [];
      for (var i = 0; i < count; ++i) dc.push.apply(dc, colourAt(i));
      var dp = Array.from(c, function (v) { return v * M; });
      dotGeom.setAttribute('position', new THREE.Float32BufferAttribute(dp, 3));
      dotGeom.setAttribute('color', new THREE.Float32BufferAttribute(dc, 3));
      var dots = {size: 3, sizeAttenuation: false, vertexColors: THREE.VertexColors};
      scene.add(new THREE.Points(dotGeom, new THREE.PointsMaterial(dots)));
    }

    // Keyframes and the start frame: a frustum along the camera's view (its +z), a ball at its
    // centre.
    T.marks.forEach(function (m) {
      var start = m.kind === 'start';
      var depth = (start ? 0.16 : 0.1) * reach, colour = start ? 0x12a150 : 0xf07f13;
      var R = new THREE.Matrix3();
      R.set.apply(R, m.rotation.map(function (v) { return v * 1e-4; }));
      var o = cams[m.index];
      var corner = function (x, y) {
        return new THREE.Vector3(x * 0.4 * depth, y * 0.3 * depth, depth).applyMatrix3(R).add(o);
      };
      var k = [corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)];
      var s = [];
      for (var j = 0; j < 4; ++j) s.push(o, k[j], k[j], k[(j + 1) % 4]);
      // A tick on the image's top edge (camera −y) shows which way is up.
      var top = corner(0, -1.6);
      s.push(k[0], top, top, k[1]);
      var fg = new THREE.BufferGeometry().setFromPoints(s);
      scene.add(new THREE.LineSegments(fg, new THREE.LineBasicMaterial({color: colour})));
      var ballGeom = new THREE.SphereBufferGeometry((start ? 0.035 : 0.022) * reach, 16, 12);
      var ball = new THREE.Mesh(ballGeom, new THREE.MeshBasicMaterial({color: colour}));
      ball.position.copy(o);
      scene.add(ball);
      k.forEach(function (q) { frame.push(q); });
    });

    var view = document.getElementById('view');
    var renderer = new THREE.WebGLRenderer({antialias: true});
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0xeef0f3);
    view.appendChild(renderer.domElement);
    var w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
    renderer.setSize(w, h);

    var up = new THREE.Vector3().fromArray(D.up).normalize();
    var camera = new THREE.PerspectiveCamera(35, w / h, 1e-3 * reach, 100 * reach);
    camera.up.copy(up);
    // A soft fill plus a light from over the viewer's left shoulder that moves with the view,
    // so the shape reads from every side.
    var fill = new THREE.HemisphereLight(0xffffff, 0x9a9a9a, 0.62);
    fill.position.copy(up);
    scene.add(fill);
    var lamp = new THREE.DirectionalLight(0xffffff, 0.55);
    lamp.position.set(-0.5, 0.8, 1);
    camera.add(lamp);
    camera.add(lamp.target);
    scene.add(camera);

    // First view: from the start camera's side, raised above the mean camera height so the
    // trajectory shows as a loop around the object, far enough back that everything fits.
    var side = new THREE.Vector3(1, 0, 0);
    if (count > 0) side.copy(cams[T.start]).sub(centre);
    side.addScaledVector(up, -side.dot(up));
    if (side.lengthSq() < 1e-12) side.set(1, 0, 0).addScaledVector(up, -up.x);
    if (side.lengthSq() < 1e-12) side.set(0, 1, 0).addScaledVector(up, -up.y);
    side.normalize();
    var elevation = 0;
    cams.forEach(function (q) {
      var r = q.clone().sub(centre);
      if (r.length() > 0)
        elevation += Math.asin(Math.max(-1, Math.min(1, r.dot(up) / r.length()))) / count;
    });
    elevation = Math.max(0.35, Math.min(1.3, elevation + 0.3));
    var z = side.clone().multiplyScalar(Math.cos(elevation));
    z.addScaledVector(up, Math.sin(elevation));
    camera.position.copy(centre).add(z);
    camera.lookAt(centre);

    // Moves the camera along its view axis until `points` fit (10 % margin), looking at the centre.
    function fit(points) {
      camera.updateMatrixWorld();
      var e = camera.matrixWorld.elements;
      var x = new THREE.Vector3(e[0], e[1], e[2]), y = new THREE.Vector3(e[4], e[5], e[6]);
      var z = new THREE.Vector3(e[8], e[9], e[10]);
      var tanV = Math.tan(camera.fov / 2 * Math.PI / 180) * 0.9, tanH = tanV * camera.aspect;
      var d = 2 * size;
      points.forEach(function (q) {
        var r = q.clone().sub(centre), rz = r.dot(z);
        d = Math.max(d, rz + Math.abs(r.dot(x)) / tanH, rz + Math.abs(r.dot(y)) / tanV,
                     rz + 0.05 * reach);
      });
      camera.position.copy(centre).addScaledVector(z, d);
    }
    fit(frame);

    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(centre);
    controls.screenSpacePanning = true;
    controls.update();
    controls.saveState();
    function refit(points) {
      controls.target.copy(centre);
      fit(points);
      controls.update();
    }
    document.getElementById('fit-all').onclick = function () { refit(frame); };
    var closeUp = document.getElementById('fit-mesh');
    if (meshPoints.length) {
      closeUp.onclick = function () { refit(meshPoints); };
      if (location.hash === '#mesh') refit(meshPoints);
    } else {
      closeUp.style.display = 'none';
    }
    function render() { renderer.render(scene, camera); }
    controls.addEventListener('change', render);
    renderer.domElement.addEventListener('dblclick', function () { controls.reset(); });
    window.addEventListener('resize', function () {
      var w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      render();
    });
    render();
  }

  try {
    var D = window.HIPPO_VIEW3D;
    if (!D || D.format !== 1)
      throw new Error('view3d_data.js did not load or is not hippo 3D view data');
    if (typeof THREE === 'undefined' || !THREE.OrbitControls)
      throw new Error('js/three.min.js or js/OrbitControls.js did not load');
    var probe = document.createElement('canvas');
    if (!(probe.getContext('webgl') || probe.getContext('experimental-webgl')))
      throw new Error('this browser has no WebGL');
    build(D);
  } catch (e) {
    document.getElementById('help').style.display = 'none';
    document.getElementById('error').textContent = '3D view failed: ' + e.message;
  }
})();
)JS";

}  // namespace

std::string WriteView3d(const fs::path& dir, const ReportInput& in, const fs::path& three_dir) {
  const std::string heading = "<h2>3D view</h2>\n";
  const fs::path three = three_dir / "three.min.js",
                 orbit = three_dir / "examples/js/controls/OrbitControls.js";
  if (!IsFile(three) || !IsFile(orbit))
    return heading +
           "<p class='cap'>The 3D view needs Debian's libjs-three (<code>apt-get install "
           "libjs-three</code>): " +
           HtmlEscape(three.string()) + " or " + HtmlEscape(orbit.string()) +
           " was missing when this report was written.</p>\n";

  const Mesh* mesh = in.meshes.empty() ? nullptr : in.meshes.back().mesh;
  if (mesh && mesh->triangles_.empty()) mesh = nullptr;
  const bool posed = std::any_of(in.frames.begin(), in.frames.end(),
                                 [](const ReportFrame& f) { return f.has_pose; });
  if (!mesh && !posed) return heading + "<p class='cap'>No mesh and no camera pose to show.</p>\n";

  nlohmann::json data = {{"format", 1}};
  std::string confidence_note;
  bool has_confidence = false;
  if (mesh) {
    const size_t n = mesh->vertices_.size();
    std::vector<int64_t> index;
    index.reserve(3 * mesh->triangles_.size());
    for (const auto& t : mesh->triangles_)
      for (int k = 0; k < 3; ++k) index.push_back(t[k]);
    nlohmann::json m = {
        {"vertices", n},
        {"position", Positions(mesh->vertices_)},
        {"index", n <= 65536 ? TypedArray("u16", 2, index) : TypedArray("u32", 4, index)},
        {"color", nullptr}};
    if (mesh->vertex_colors_.size() == n) {
      std::vector<int64_t> rgb;
      rgb.reserve(3 * n);
      for (const auto& c : mesh->vertex_colors_)
        for (int k = 0; k < 3; ++k) rgb.push_back(Byte(c[k]));
      m["color"] = TypedArray("u8", 1, rgb);
    }
    if (in.confidence.size() == n) {
      std::vector<int64_t> conf;
      conf.reserve(n);
      for (float c : in.confidence) conf.push_back(Byte(c));
      m["confidence"] = TypedArray("u8", 1, conf);
      has_confidence = true;
    } else if (!in.confidence.empty()) {
      confidence_note = " (colour confidence left out: " + std::to_string(in.confidence.size()) +
                        " values for " + std::to_string(n) + " vertices)";
    }
    data["mesh"] = m;
  }

  // The trajectory: camera centres in the object frame (obj_from_cam), so the
  // mesh stays put and the camera moves around it as in the sequence.
  std::vector<Eigen::Vector3d> centres;
  nlohmann::json gaps = nlohmann::json::array(), marks = nlohmann::json::array();
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  bool after_gap = false;
  size_t keyframes = 0;
  for (const auto& f : in.frames) {
    if (!f.has_pose) {
      after_gap = true;
      continue;
    }
    const Eigen::Isometry3d obj_from_cam = f.cam_from_obj.inverse();
    const int i = int(centres.size());
    if (after_gap && i > 0) gaps.push_back(i);
    after_gap = false;
    centres.push_back(obj_from_cam.translation());
    up += obj_from_cam.linear() * Eigen::Vector3d(0, -1, 0);  // OpenCV cameras: y points down
    if (i == 0 || f.keyframe) {
      std::vector<int64_t> r;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r.push_back(std::llround(obj_from_cam.linear()(a, b) * 1e4));
      marks.push_back({{"index", i},
                       {"im_id", f.im_id},
                       {"kind", i == 0 ? "start" : "keyframe"},
                       {"rotation", r}});
    }
    keyframes += f.keyframe;
  }
  // The scene's up: the cameras' mean up, so orbiting keeps the sequence's upright; the
  // first view's up without poses.
  if (up.norm() < 1e-6) up = in.view_rotation.transpose() * Eigen::Vector3d(0, -1, 0);
  up.normalize();
  std::vector<int64_t> flat;
  for (const auto& c : centres)
    for (int k = 0; k < 3; ++k) flat.push_back(Tenth(c[k]));
  data["trajectory"] = {{"centre", flat}, {"gap_before", gaps}, {"marks", marks}, {"start", 0}};
  data["up"] = {std::round(up.x() * 1e4) / 1e4, std::round(up.y() * 1e4) / 1e4,
                std::round(up.z() * 1e4) / 1e4};

  WriteFileAtomic(dir / "js" / "three.min.js", ReadTextFile(three));
  WriteFileAtomic(dir / "js" / "OrbitControls.js", ReadTextFile(orbit));
  WriteFileAtomic(dir / "view3d_data.js", "window.HIPPO_VIEW3D = " + data.dump() + ";\n");

  std::ostringstream page;
  page << "<!doctype html><html><head><meta charset='utf-8'><title>3D view: "
       << HtmlEscape(in.title) << "</title><style>:root{--head:" << kView3dHeaderPx << "px}"
       << kStyle << "</style></head><body>\n<div id='head'><div>";
  if (mesh)
    page << "Final mesh v" << in.meshes.back().version << " (" << HtmlEscape(in.meshes.back().label)
         << ", " << Thousands(mesh->vertices_.size())
         << " vertices) in the object frame, and the camera around it";
  else
    page << "No mesh: the camera in the object frame";
  page << HtmlEscape(confidence_note) << ".</div><div>";
  if (centres.empty())
    page << "No frame has a camera pose.";
  else
    page << "<span class='key time'></span>camera centre of the " << Thousands(centres.size())
         << " frames with a pose, light to dark over time<span class='key kf'></span>"
         << Thousands(keyframes)
         << " keyframes (frustum: view direction, tick: image top)"
            "<span class='key start'></span>start frame";
  page << "</div><div><span id='help'>Drag: rotate, right-drag: pan, wheel: zoom, double-click: "
          "back to this view.<button id='fit-all'>whole view</button>"
          "<button id='fit-mesh'>mesh close-up</button>";
  if (has_confidence)
    page << "<label><input type='checkbox' id='confidence'> colour confidence</label>"
            "<span id='ramp'><span class='key ramp'></span>low to high</span>";
  page << "</span><span id='error'></span></div></div>\n<div id='view'></div>\n"
          "<script src='js/three.min.js'></script>\n<script src='js/OrbitControls.js'></script>\n"
          "<script src='view3d_data.js'></script>\n<script>"
       << kScript << "</script>\n</body></html>\n";
  WriteFileAtomic(dir / "view3d.html", page.str());

  return heading +
         "<iframe src='view3d.html' title='3D view' style='width:100%;height:620px;border:1px "
         "solid #ccc'></iframe>\n"
         "<p class='cap'><a href='view3d.html'>Open the 3D view on its own page</a>.</p>\n";
}

}  // namespace hippo
