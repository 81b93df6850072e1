#pragma once
// Node progress and cancellation for vdb/ tools (every family that runs one: apt, cass, fastmarch,
// lines, segment): the tool's percentages become node progress in
// [from, to] on the calling thread; worker threads (percent < 0) only ask for cancellation.
#include "graph/node.h"

#include <openvdb/util/NullInterrupter.h>

#include <string>

namespace soma::nodes {

class ContextProgress : public openvdb::util::NullInterrupter {
public:
    ContextProgress(const graph::ComputeContext& ctx, double from, double to, std::string what)
        : ctx_(ctx), from_(from), to_(to), what_(std::move(what)) {}
    bool wasInterrupted(int percent) override {
        if (percent < 0) return ctx_.cancelled();
        ctx_.progress(from_ + (to_ - from_) * percent / 100.0, what_); // throws NodeError when cancelled
        return false;
    }

private:
    const graph::ComputeContext& ctx_;
    double from_, to_;
    std::string what_;
};

} // namespace soma::nodes
