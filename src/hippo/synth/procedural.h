#pragma once
// Meshes the project generates itself: the demo object and the table.
#include "hippo/types/mesh.h"

namespace hippo {

// A textured box (8 × 6 × 14 cm, metres, z up, base at z = 0) whose six faces
// carry different procedural patterns and an off-centre disc, so that no
// rotation of it looks like another. Each face is a (subdiv × subdiv) grid.
Mesh MakeDemoObject(int subdiv = 12);

// A square textured table top of side `size_m` in the plane z = 0, centred at
// the origin, with a wood-like procedural texture repeated across it.
Mesh MakeTable(double size_m = 1.2);

// Replaces a mesh's appearance (texture, colours) with vertex colours from a
// sum of eight plane waves of random direction and incommensurate frequency
// (1.5 to 12 cycles across the object) in brightness and hue: a pattern that
// repeats nowhere on the object, so that every pose of it looks different, for
// geometry-only models (YCB-V, LINEMOD without textures). Deterministic in seed.
void PaintProcedural(Mesh* mesh, unsigned seed = 1);

}  // namespace hippo
