#include "io/scene_loader.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "io/file_io.h"
#include "io/obj_reader.h"
#include "io/stl_reader.h"
#include "io/vs3_reader.h"

namespace ff {

Scene loadScene(const std::string& spec, const ReadOptions& options) {
    if (spec.rfind("builtin:", 0) == 0) return makeBuiltinScene(spec);
    if (isVs3Path(spec)) return readVs3(spec, options).scene;
    if (isStlPath(spec)) return readStl(spec, options);
    return readObj(spec, options);
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
    // A link or a device (/dev/stdout, /dev/null) in place: a rename would replace it (io/file_io.h).
    const bool inPlace = writesInPlace(path);
    const std::string tmp = inPlace ? path : path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw InputError(path, 0, std::string("cannot write file: ") + std::strerror(errno));
        write(out);
        out.flush();
        if (!out) {
            if (!inPlace) std::filesystem::remove(tmp);
            throw InputError(path, 0, "error while writing file");
        }
    }
    if (!inPlace) moveIntoPlace(tmp, path);
}

void writeFileAtomically(const std::string& path, const std::string& content) {
    AtomicFile file(path);
    file.write(content);
    file.commit();
}

}  // namespace ff
