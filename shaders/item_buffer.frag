#version 330 core
// The ID comes from a flat vertex attribute (gl_PrimitiveID is wrong under softpipe and restarts per
// draw). A surface seen from its back occludes but belongs to no patch: 0xfffffffe (kBackFace).
flat in uint vPatchId;
layout(location = 0) out uint outId;
void main() {
    outId = gl_FrontFacing ? vPatchId : 0xfffffffeu;
}
