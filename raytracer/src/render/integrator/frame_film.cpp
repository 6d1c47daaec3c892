// The frame's film: layer table, metadata (frame_film.h).
#include "render/integrator/frame_film.h"

#include "render/perf/huge_pages.h"

#include <algorithm>
#include <ctime>
#include <stdexcept>

namespace snowfx::render {

const std::vector<LayerSpec>& film_layers() {
    static const std::vector<LayerSpec> specs = {
        {"beauty", {"R", "G", "B"}}, {"variance", {"R", "G", "B"}}, {"spp", {"count"}},   {"albedo", {"R", "G", "B"}},
        {"normal", {"X", "Y", "Z"}}, {"depth", {"Z"}},              {"object_id", {"id"}}};
    return specs;
}

Film empty_film(int W, int H) {
    Film film;
    film.width = W;
    film.height = H;
    for (const LayerSpec& s : film_layers()) {
        Film::Layer& l = film.layers[s.name];
        l.channels = s.channels;
        assign_on_huge_pages(l.data, size_t(W) * H * l.channels.size(), 0.0f);
    }
    return film;
}

int channel_index(const Film& film, const std::string& layer, const std::string& channel) {
    auto it = film.layers.find(layer);
    if (it == film.layers.end()) throw std::runtime_error("render_frame: resume film has no layer \"" + layer + "\"");
    const auto& ch = it->second.channels;
    for (size_t i = 0; i < ch.size(); ++i)
        if (ch[i] == channel) return int(i);
    throw std::runtime_error("render_frame: resume film has no channel " + layer + "." + channel);
}

void identity_metadata(const FrameJob& job, Film& film) {
    for (const auto& [k, v] : job.metadata) film.metadata[k] = v;
    film.metadata["snowfx:spp"] = std::to_string(job.spp);
    film.metadata["snowfx:seed"] = std::to_string(job.seed);
    film.metadata["snowfx:frame"] = std::to_string(job.frame);
    film.metadata["snowfx:filter"] = job.scene->render.filter;
    film.metadata["snowfx:max_depth"] = std::to_string(job.scene->render.max_depth);
    // Independent replicas behind each pixel's variance: its degrees of freedom are replicas - 1.
    film.metadata["snowfx:replicas"] =
        std::to_string(std::clamp(std::min(job.scene->render.replicas, job.spp), 1, kMaxReplicas));
}

double process_cpu_seconds() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace snowfx::render
