#version 330 core
// Item buffer for coincident patches (twins and subsurfaces, core/coincidence.h): the same IDs as
// item_buffer.frag, with depth biased so that ties resolve by meaning. Closeness (near / distance with
// reversed Z, 1 - depth otherwise, both grow toward the eye) is scaled by a relative bias: back faces
// move back by kBias, so a front face at the same distance wins; front faces of subsurfaces move
// forward by kBias per layer, so a subsurface wins over its base. kBias = 2^-16: 500 times the float
// depth's relative resolution (2^-24) and the positions' rounding (6e-8), so coplanar polygons with
// different triangulations never tie; a real front face closer than 1.5e-5 of the distance behind a
// back face of a twin is lost, far below what the item buffer resolves.
flat in uint vPatchId;
flat in uint vLayer;
uniform bool reversedDepth;
layout(location = 0) out uint outId;
const float kBias = 1.0 / 65536.0;
void main() {
    float closeness = reversedDepth ? gl_FragCoord.z : 1.0 - gl_FragCoord.z;
    closeness *= gl_FrontFacing ? 1.0 + kBias * float(vLayer) : 1.0 - kBias;
    gl_FragDepth = reversedDepth ? closeness : 1.0 - closeness;
    outId = gl_FrontFacing ? vPatchId : 0xfffffffeu;
}
