// Writing a Scene as a .tgvis file (docs/tgvis.md). Both functions validate the scene first
// and throw TgvisError (tgvis_error.h): kind InvalidScene with a message naming the
// structure and quantity at fault, or kind IO naming the path and the system's reason.
#pragma once
#include <string>

#include "vis/scene.h"
#include "vis/tgvis_error.h"

namespace tg::vis {

// The file's bytes: header, JSON manifest, binary section.
std::string encodeTgvis(const Scene& scene);
// encodeTgvis, then the bytes to path (created or truncated).
void writeTgvis(const std::string& path, const Scene& scene);
// Only the checks (what encodeTgvis throws for an invalid scene).
void validateScene(const Scene& scene);

}  // namespace tg::vis
