// The scene as described by a scene file (schema version 1), after strict
// validation. Angles are converted to radians here; lengths are metres.
// Per-frame state (turntable orbit, generator outputs) is derived from this
// by the host; the renderer never sees JSON.
#pragma once

#include "scene/geometry.h"
#include "scene/param_table.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace snowfx {

struct RenderSettings {
    int width = 640, height = 360;
    int spp = 16;
    uint64_t seed = 0;
    std::string output = "out/render_####.exr";  // PNG preview written beside it
    int max_depth = 8;
    std::string filter = "gaussian";  // box | gaussian | blackman_harris
    double filter_radius = 1.5;       // pixels
    int replicas = 2;                 // independent randomisations of each pixel's samples (variance estimate)
    double exposure = 0.0;            // stops
    std::string view = "Standard";    // OCIO view for the PNG preview
    int frame_start = 1, frame_end = 1;
    double fps = 24.0;
    // Memory the render may use (GB = 1e9 bytes; 0: 80 % of the machine's):
    // estimates over it are refused before allocating (scene/memory_limit.h).
    // `snowfx render --memory-limit GB` overrides it.
    double memory_limit_gb = 0.0;
};

struct CameraDesc {
    std::string type = "pinhole";  // pinhole | thin_lens | orthographic | environment
    glm::dvec3 position{0, 1, 5}, look_at{0, 0, 0}, up{0, 1, 0};
    double fov = 0.6981317;        // vertical, radians (40 deg in the file); pinhole, thin_lens
    double view_height = 2.0;      // orthographic: height of the view, m
    double aperture = 0.0;         // lens radius, m
    double focus_distance = 0.0;   // 0: distance to look_at
    double shutter_open = 0.0, shutter_close = 0.0;  // fraction of a frame
};

struct TurntableDesc {
    bool enabled = false;
    int frames = 120;
    double degrees_per_cycle = 360.0;  // stored in radians per cycle
    glm::dvec3 axis{0, 1, 0};
    glm::dvec3 pivot{0, 0, 0};
    std::string target = "camera";     // "camera" orbits; or an object name rotates it
};

struct LightDesc { std::string type; ParamSet params; };           // sun, sky, environment, point, ...
struct MaterialDesc { std::string name; std::string type; ParamSet params; };

struct TransformDesc {
    glm::dvec3 translate{0}, rotate{0} /* radians, XYZ order */, scale{1};
    glm::mat4 matrix() const;
};

struct ObjectDesc {
    std::string name;
    std::string kind;          // mesh | plane | box | sphere | cylinder | terrain
    std::string file;          // mesh: path resolved against the scene file's folder
    ParamSet shape;            // primitive parameters (size, radius, segments, noise...)
    TransformDesc transform;
    std::string material;
    bool visible = true;
    uint32_t object_id = 0;    // 1-based index in the file
    std::string mask_attribute;  // per-vertex property used as paint mask, "" = none
};

struct GeneratorDesc {
    std::string name;
    std::string plugin;        // plugin library name or path ("snow" = the bundled one)
    std::string generator;     // generator id within the plugin
    ParamSet params;           // validated against the plugin's schema
    std::vector<std::string> targets;    // object names it acts on ("*" = all)
    std::vector<std::string> occluders;  // empty = all visible objects
    std::string material;      // material for its outputs ("" = plugin's suggestion)
    bool hide_targets = false;
    uint64_t seed = 0;         // the generator's "seed"; default the file's render/seed
};

struct Scene {
    std::string path;          // the scene file
    RenderSettings render;
    CameraDesc camera;
    TurntableDesc turntable;
    std::vector<LightDesc> lights;
    std::vector<MaterialDesc> materials;
    std::vector<ObjectDesc> objects;
    std::vector<GeneratorDesc> generators;

    const MaterialDesc* material(const std::string& name) const {
        for (auto& m : materials) if (m.name == name) return &m;
        return nullptr;
    }
};

}  // namespace snowfx
