// The film of a frame as render_frame builds, snapshots and resumes it:
// its layer table, copying pixels between films, the metadata that
// identifies a frame, and the thread that writes periodic checkpoints.
#pragma once

#include "render/api.h"

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace snowfx::render {

constexpr int kMaxReplicas = 8;  // RenderSettings::replicas is at most this

// The film's layers, in one table so rendering, snapshots and resuming agree.
struct LayerSpec { const char* name; std::vector<std::string> channels; };
const std::vector<LayerSpec>& film_layers();

// A W×H film with every layer of film_layers(), zeroed.
Film empty_film(int W, int H);

// Index of `channel` in `layer` of `film`; throws naming what is missing.
int channel_index(const Film& film, const std::string& layer, const std::string& channel);

// What identifies the frame a film belongs to (checked before resuming).
void identity_metadata(const FrameJob& job, Film& film);

// CPU time of the whole process (all threads), in seconds.
double process_cpu_seconds();

// Copies whole pixels of every film layer from `src` (any channel order) to
// `dst` (film_layers() order); the channel mapping is looked up once.
class PixelCopier {
public:
    PixelCopier(const Film& src, Film& dst) {
        for (const LayerSpec& s : film_layers()) {
            const Film::Layer& from = src.layers.at(s.name);
            Film::Layer& to = dst.layers.at(s.name);
            const bool same = from.channels == to.channels;
            for (size_t c = 0; c < to.channels.size(); ++c)
                channels_.push_back({from.data.data(), from.channels.size(), size_t(channel_index(src, s.name, to.channels[c])),
                                     to.data.data(), to.channels.size(), c, same});
        }
    }
    // Pixels [p, p + count).
    void copy(size_t p, size_t count = 1) const {
        for (const Channel& c : channels_) {
            if (c.same_layout) {  // whole layer rows at once when both sides agree
                if (c.to_index == 0) std::copy_n(c.from + p * c.from_stride, count * c.from_stride, c.to + p * c.to_stride);
                continue;
            }
            for (size_t q = p; q < p + count; ++q) c.to[q * c.to_stride + c.to_index] = c.from[q * c.from_stride + c.from_index];
        }
    }

private:
    struct Channel {
        const float* from; size_t from_stride, from_index;
        float* to; size_t to_stride, to_index;
        bool same_layout;  // the layer's channels in the same order on both sides
    };
    std::vector<Channel> channels_;
};

// Calls `write` every `seconds` from its own thread until destroyed (also
// when the render throws), so a hard kill loses at most that much work.
// Writing competes with the render for the cores (a zip-compressed 640x360
// checkpoint costs ~0.17 CPU s, bench_farm_checkpoint), so the wait after a
// write is at least 20x that write's duration: checkpoints never take more
// than ~5 % of the time, whatever the period asked and the image size.
class PeriodicCheckpoint {
public:
    PeriodicCheckpoint(double seconds, std::function<void()> write) {
        if (seconds <= 0 || !write) return;
        thread_ = std::thread([this, seconds, write = std::move(write)] {
            std::unique_lock<std::mutex> lock(mutex_);
            std::chrono::duration<double> wait(seconds);
            while (!wake_.wait_for(lock, wait, [this] { return finished_; })) {
                lock.unlock();
                const auto t0 = std::chrono::steady_clock::now();
                write();
                const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
                wait = std::max(std::chrono::duration<double>(seconds), 20 * took);
                lock.lock();
            }
        });
    }
    ~PeriodicCheckpoint() {
        if (!thread_.joinable()) return;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            finished_ = true;
        }
        wake_.notify_one();
        thread_.join();
    }

private:
    std::mutex mutex_;
    std::condition_variable wake_;
    bool finished_ = false;
    std::thread thread_;
};

}  // namespace snowfx::render
