#version 330 core
// Item buffer: positions relative to the scene's centre (float), one patch ID per vertex.
layout(location = 0) in vec3 position;
layout(location = 1) in uint patchId;
layout(location = 2) in uint layer;  // subsurface layer (core/coincidence.h); read by item_buffer_coincident.frag
uniform mat4 viewProjection;  // double on the CPU, rounded once
flat out uint vPatchId;
flat out uint vLayer;
void main() {
    vPatchId = patchId;
    vLayer = layer;
    gl_Position = viewProjection * vec4(position, 1.0);
}
