// Item-buffer dumps as OpenEXR (the only code that includes OpenEXR headers; no GL), readable by
// standard EXR tools (exrheader, image viewers). One scanline image per receiver, ZIP-compressed:
//   id     UINT   patch ID; 0xffffffff: nothing seen, 0xfffffffe: a back face
//   dff    FLOAT  the pixel's delta form factor (the table weight, rounded to float: for people)
//   depth  FLOAT  distance from the eye along the face's forward axis, scene units; +inf: nothing
//   R,G,B  HALF   preview: IDs hashed to colours, nothing black, back faces dark grey
// Rows are flipped (EXR row y = atlas row height-1-y), so the atlas shows upright with the top face at
// the bottom of the image. Header attributes, all prefixed ff: Format ("formfactor item buffer", what
// marks a dump), FormatVersion, Version, ReceiverPoint and ReceiverNormal (v3d, absolute), Receiver (the
// same as text), ReceiverIndex, EyeOffset, Method, Resolution, PlaneHalfWidth, DeltaRule, FaceLayout,
// RowOrder, Id and Depth (meanings), Backend, GlRenderer, SceneSource, SceneHash, PatchCount. `reduce`
// uses the IDs and the attributes only: the dff channel is float, the row comes from the double table.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "raster/item_buffer_dump.h"

namespace ff {

// Writes atomically (a temporary file renamed into place: a failed write leaves nothing). Throws
// InputError naming the path (unwritable folder, bad dump).
void writeItemBufferExr(const std::string& path, const ItemBufferDump& dump);

// Throws InputError naming the path and the problem: cannot be read, not an OpenEXR file, corrupt or
// truncated, foreign (an EXR without formfactor's attributes or channels), or inconsistent (sizes,
// attribute values, IDs out of range).
ItemBufferDump readItemBufferExr(const std::string& path);
// The same from the bytes of a file; `source` names it in messages.
ItemBufferDump parseItemBufferExr(const std::string& bytes, const std::string& source);

// A difference image for golden tests (RGB only): red where the IDs differ, the expected preview at a
// quarter brightness elsewhere. Same layout required.
void writeItemBufferDiffExr(const std::string& path, const ItemBufferDump& expected, const ItemBufferDump& actual);

// compute --dump-item-buffers DIR: creates DIR (and its parents) if needed and proves it writable by
// creating and removing a file there, before any work; throws InputError naming DIR.
void prepareDumpDirectory(const std::string& dir);
// DIR/receiver-000012.exr
std::string receiverDumpPath(const std::string& dir, size_t receiver);

// The dff channel as stored (float table weights, atlas rows bottom-up), for golden comparisons; throws
// as readItemBufferExr.
std::vector<float> readItemBufferDffChannel(const std::string& path);

// Linear RGB of an ID in the preview layer.
std::array<float, 3> itemBufferPreviewColour(uint32_t id);

std::string openExrVersion();  // e.g. "3.1.5"

}  // namespace ff
