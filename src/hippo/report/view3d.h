#pragma once
// The report's interactive 3D view (WebGL, three.js): the final mesh with its
// vertex colours in the object frame and the camera trajectory around it.
// It lives on its own page, report/view3d.html, which index.html embeds in an
// iframe: the page can then be opened full-window or screenshotted alone at a
// known size (scripts/check_report_3d.sh), and a browser without WebGL breaks
// that frame only, never the rest of the report.
//
// Everything loads under file:// (where Chromium refuses fetch/XHR): the data
// is a script, view3d_data.js, that assigns the global HIPPO_VIEW3D, and
// Debian's libjs-three is copied into report/js/ so the folder is
// self-contained.
#include <filesystem>
#include <string>

#include "hippo/report/report.h"

namespace hippo {

// Where Debian's libjs-three installs the non-module builds (global THREE).
inline const std::filesystem::path kThreeJsDir = "/usr/share/javascript/three";

// The height of view3d.html's caption strip above the canvas [CSS px]; the
// check crops it off before looking at the canvas.
constexpr int kView3dHeaderPx = 64;

// Writes view3d.html, view3d_data.js and js/{three.min.js,OrbitControls.js}
// into report_dir and returns the index.html section that embeds the page.
// Without three.js in three_dir (libjs-three not installed), or with neither
// a mesh nor a pose to show, it writes none of them and the section says why.
std::string WriteView3d(const std::filesystem::path& report_dir, const ReportInput& input,
                        const std::filesystem::path& three_dir = kThreeJsDir);

}  // namespace hippo
