// Bit allocation: narrow each animated track's fields one bit at a time, round
// robin over tracks (so no track takes the whole error budget first), keeping a
// narrowing only if the whole clip stays within the target. A track is
// re-encoded for every trial, since its fits depend on its decoded values. Then,
// for the chained codec, the same search per block of keys: a track's grid is set
// by its worst moment, and most blocks can do with a coarser one.
#include <algorithm>
#include <vector>

#include "codec/compressor.h"

namespace vela::codec {

void Compressor::allocate_bits(double target) {
  poses_.refresh();
  if (poses_.max_error() > target) return;
  struct Field {
    TrackType type;
    uint32_t joint;
    int index;
  };
  std::vector<Field> open;
  for (size_t t = 0; t < 3; ++t) {
    const FieldBits lowest = min_bits(TrackType(t)), highest = max_bits(TrackType(t));
    for (uint32_t j = 0; j < num_joints(); ++j) {
      if (plan(TrackType(t), j).kind != TrackKind::animated) continue;
      for (int i = 0; i < 3; ++i)
        if (highest.b[i] > 0 && plan(TrackType(t), j).bits.b[i] > lowest.b[i])
          open.push_back({TrackType(t), j, i});
    }
  }
  // Coarse steps first (fewer trials), then single bits; every field is tried
  // again at each smaller step.
  for (const int step : {4, 2, 1}) {
    std::vector<Field> active = open;
    while (!active.empty()) {
      std::vector<Field> next;
      for (const Field& f : active) {
        TrackPlan& p = plan(f.type, f.joint);
        const int before = p.bits.b[f.index];
        if (before - step < min_bits(f.type).b[f.index]) continue;
        p.bits.b[f.index] = uint8_t(before - step);
        update(f.type, f.joint);
        poses_.refresh();
        if (poses_.max_error() <= target) {
          next.push_back(f);
          continue;
        }
        p.bits.b[f.index] = uint8_t(before);
        update(f.type, f.joint);
        poses_.refresh();
      }
      active = std::move(next);
    }
  }
}

namespace {

// Blocks × samples × joints up to which every block gets trials of its own (about a
// second of compression on this kind of machine: 13_07 is 1e7, a minute of 44 joints
// at 30 Hz about 2e8).
constexpr double kEachBlockWork = 1e9;

// The frames a block of velocity_chained keys decides: each velocity sets the
// poses up to its segment's end (the chain refits every velocity from the decoded
// pose, so a block's grid does not move the errors of later blocks).
struct FrameSpan {
  uint32_t first = 0, last = 0;
};
FrameSpan block_frames(const std::vector<uint32_t>& frames, uint32_t block) {
  const size_t first_key = size_t(block) * kChainedBlockKeys;
  const size_t end_key = std::min(first_key + kChainedBlockKeys, frames.size() - 1);
  return {frames[first_key], frames[end_key]};
}

}  // namespace

void Compressor::coarsen_blocks_together(double target) {
  std::vector<double> frame_max(source_.num_samples);
  const auto within = [&](const TrackPlan& p, uint32_t block) {
    const FrameSpan span = block_frames(p.frames, block);
    for (uint32_t f = span.first; f <= span.last; ++f)
      if (frame_max[f] > target) return false;
    return true;
  };
  // Each round tries one more doubling on every block that took the last one, a
  // track at a time: all its blocks at once, then back where a block's frames fail.
  for (uint8_t level = 1; level <= kMaxBlockCoarsening; ++level) {
    for (uint32_t t = 0; t < 3 * num_joints(); ++t) {
      const TrackType type = TrackType(t / num_joints());
      const uint32_t j = t % num_joints();
      TrackPlan& p = plan(type, j);
      if (p.kind != TrackKind::animated) continue;
      std::vector<uint32_t> trial;
      for (uint32_t b = 0; b < p.block_coarsening.size(); ++b)
        if (p.block_coarsening[b] == level - 1) trial.push_back(b);
      if (trial.empty()) continue;
      const std::vector<uint8_t> before = p.block_coarsening;
      for (const uint32_t b : trial) p.block_coarsening[b] = level;
      update(type, j);
      poses_.refresh();
      if (poses_.max_error() <= target) continue;
      for (uint32_t s = 0; s < source_.num_samples; ++s) {
        frame_max[s] = 0;
        for (uint32_t k = 0; k < num_joints(); ++k) frame_max[s] = std::max(frame_max[s], poses_.error(k, s));
      }
      for (const uint32_t b : trial)
        if (!within(p, b)) p.block_coarsening[b] = uint8_t(level - 1);
      update(type, j);
      poses_.refresh();
      if (poses_.max_error() <= target) continue;
      p.block_coarsening = before;  // the blocks were not independent after all
      update(type, j);
      poses_.refresh();
    }
  }
}

void Compressor::coarsen_each_block(double target) {
  struct Block {
    TrackType type;
    uint32_t joint;
    uint32_t index;
  };
  std::vector<Block> open;
  for (size_t t = 0; t < 3; ++t)
    for (uint32_t j = 0; j < num_joints(); ++j)
      for (uint32_t b = 0; b < plan(TrackType(t), j).block_coarsening.size(); ++b)
        open.push_back({TrackType(t), j, b});
  // Round robin over every block of every track, one doubling at a time (kept if
  // the clip stays within target and the track got smaller).
  while (!open.empty()) {
    std::vector<Block> next;
    for (const Block& block : open) {
      TrackPlan& p = plan(block.type, block.joint);
      uint8_t& coarsening = p.block_coarsening[block.index];
      if (coarsening >= kMaxBlockCoarsening) continue;
      const uint64_t bits_before = p.encoded.bits.bit_size();
      ++coarsening;
      update(block.type, block.joint);
      poses_.refresh();
      if (poses_.max_error() <= target && p.encoded.bits.bit_size() < bits_before) {
        next.push_back(block);
        continue;
      }
      --coarsening;
      update(block.type, block.joint);
      poses_.refresh();
    }
    open = std::move(next);
  }
}

void Compressor::coarsen_blocks(double target) {
  if (settings_.codec != Codec::velocity_chained) return;
  poses_.refresh();
  if (poses_.max_error() > target) return;
  uint64_t blocks = 0;
  for (size_t t = 0; t < 3; ++t)
    for (uint32_t j = 0; j < num_joints(); ++j) {
      TrackPlan& p = plan(TrackType(t), j);
      if (p.kind != TrackKind::animated) continue;
      p.block_coarsening.assign((p.frames.size() - 1 + kChainedBlockKeys - 1) / kChainedBlockKeys, 0);
      blocks += p.block_coarsening.size();
    }
  // A trial per block re-measures the whole clip: the best search, affordable up to
  // clips of a few minutes; longer ones try a track's blocks together.
  const double work = double(blocks) * double(source_.num_samples) * double(num_joints());
  if (work <= kEachBlockWork)
    coarsen_each_block(target);
  else
    coarsen_blocks_together(target);
}

}  // namespace vela::codec
