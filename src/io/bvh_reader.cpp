// Reader for Biovision BVH motion capture.
//
//   HIERARCHY
//   ROOT name { OFFSET x y z  CHANNELS n c1 .. cn  JOINT name { ... }  End Site { OFFSET x y z } }
//   MOTION
//   Frames: F
//   Frame Time: seconds
//   F lines of values, one per channel, in hierarchy order
//
// Each joint's local transform is T(OFFSET) · C1 · C2 · ... · Cn for its channels
// in the order listed, where a rotation channel is a rotation about its axis (in
// degrees) and a position channel a translation along it; see readers.h.
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/sjson_lexer.h"
#include "vela/error.h"
#include "vela/readers.h"

namespace vela {
namespace {

using io::quoted;

constexpr double kBvhVertexDistance = 3.0;  // file units
constexpr size_t kMaxChannelsPerJoint = 6;
// Frame Time is usually written with few digits ("0.0083333" for 120 Hz).
constexpr double kRateSnapTolerance = 1e-4;

enum class Channel : uint8_t { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool parse_channel(std::string_view word, Channel& out) {
  static constexpr struct {
    const char* name;
    Channel channel;
  } kNames[] = {{"Xposition", Channel::kXpos}, {"Yposition", Channel::kYpos}, {"Zposition", Channel::kZpos},
                {"Xrotation", Channel::kXrot}, {"Yrotation", Channel::kYrot}, {"Zrotation", Channel::kZrot}};
  for (const auto& n : kNames)
    if (equals_ignoring_case(word, n.name)) {
      out = n.channel;
      return true;
    }
  return false;
}

bool is_rotation(Channel c) { return c >= Channel::kXrot; }
int axis_of(Channel c) { return int(c) % 3; }

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

struct Joint {
  std::string name;
  int32_t parent = kNoParent;
  Vec3d offset;
  std::vector<Channel> channels;
  size_t first_value = 0;  // index of its first channel in a frame line
};

std::string stem_of(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.size() > 4 && equals_ignoring_case(std::string_view(name).substr(name.size() - 4), ".bvh"))
    name.resize(name.size() - 4);
  return name;
}

class BvhParser {
 public:
  BvhParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}
  RawClip parse();

 private:
  struct Word {
    std::string_view text;
    uint32_t line = 0;
  };

  [[noreturn]] void fail(uint32_t line, const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(line) + ": " + what);
  }
  void check_line_lengths() const;
  Word next();
  Word expect_word(const char* what) {
    const Word w = next();
    if (w.text.empty()) fail(w.line, std::string("expected ") + what + ", found end of file (truncated?)");
    return w;
  }
  void expect_keyword(const char* keyword) {
    const Word w = expect_word(keyword);
    if (!equals_ignoring_case(w.text, keyword))
      fail(w.line, std::string("expected '") + keyword + "', found " + quoted(w.text));
  }
  double number(const Word& w) const;
  uint64_t count(const Word& w, const char* what) const;
  Vec3d read_offset();
  void read_channels(Joint& joint);
  void read_joint(int32_t parent, size_t depth);
  void read_end_site();
  // After "Frames:" / "Frame Time:", which may or may not be split from their colon.
  Word value_after(const char* label, const char* label_without_colon);
  void read_motion_header();
  void read_frames(RawClip& clip);
  void set_frame(RawClip& clip, uint32_t frame, const std::vector<double>& values) const;

  std::string_view text_;
  std::string source_;
  size_t pos_ = 0;
  uint32_t line_ = 1;
  std::vector<Joint> joints_;
  std::unordered_map<std::string, uint32_t> joint_lines_;  // name -> line, to report duplicates
  size_t num_values_ = 0;                                  // per frame
  uint64_t frames_ = 0;
  double sample_rate_ = 0;
};

void BvhParser::check_line_lengths() const {
  size_t start = 0;
  uint32_t line = 1;
  while (start < text_.size()) {
    const void* eol = std::memchr(text_.data() + start, '\n', text_.size() - start);
    const size_t end = eol ? size_t(static_cast<const char*>(eol) - text_.data()) : text_.size();
    if (end - start > kMaxLineBytes)
      fail(line, "line longer than " + std::to_string(kMaxLineBytes) + " bytes (not a BVH file?)");
    start = end + 1;
    ++line;
  }
}

BvhParser::Word BvhParser::next() {
  while (pos_ < text_.size() && (is_blank(text_[pos_]) || text_[pos_] == '\n'))
    line_ += text_[pos_++] == '\n';
  const size_t start = pos_;
  while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
  return {text_.substr(start, pos_ - start), line_};
}

double BvhParser::number(const Word& w) const {
  double v = 0;
  if (!io::parse_double(w.text, v)) fail(w.line, quoted(w.text) + " is not a number");
  if (!std::isfinite(v)) fail(w.line, "value " + quoted(w.text) + " is not finite");
  return v;
}

uint64_t BvhParser::count(const Word& w, const char* what) const {
  double v = 0;
  if (!io::parse_double(w.text, v) || !(v >= 0) || v != std::floor(v) || v > 1e18)
    fail(w.line, std::string("expected a whole number for ") + what + ", found " + quoted(w.text));
  return uint64_t(v);
}

Vec3d BvhParser::read_offset() {
  Vec3d v;
  for (int i = 0; i < 3; ++i) v[i] = number(expect_word("an OFFSET value"));
  return v;
}

void BvhParser::read_channels(Joint& joint) {
  const Word n_word = expect_word("the number of channels");
  const uint64_t n = count(n_word, "CHANNELS");
  if (n > kMaxChannelsPerJoint)
    fail(n_word.line, "joint '" + joint.name + "' has " + std::to_string(n) + " channels; at most " +
                          std::to_string(kMaxChannelsPerJoint) + " are allowed");
  for (uint64_t i = 0; i < n; ++i) {
    const Word w = expect_word("a channel name");
    Channel c;
    if (!parse_channel(w.text, c))
      fail(w.line, "unknown channel " + quoted(w.text) + " (expected X/Y/Zposition or X/Y/Zrotation)");
    for (const Channel seen : joint.channels)
      if (seen == c)
        fail(w.line, "channel " + quoted(w.text) + " listed twice for joint '" + joint.name + "'");
    joint.channels.push_back(c);
  }
  joint.first_value = num_values_;
  num_values_ += joint.channels.size();
}

void BvhParser::read_end_site() {
  expect_keyword("Site");
  expect_keyword("{");
  for (;;) {
    const Word w = expect_word("'OFFSET' or '}'");
    if (w.text == "}") return;
    if (!equals_ignoring_case(w.text, "OFFSET"))
      fail(w.line, "unexpected " + quoted(w.text) + " in an End Site");
    read_offset();  // End Sites are not joints: their offset is dropped
  }
}

void BvhParser::read_joint(int32_t parent, size_t depth) {
  const Word name = expect_word("a joint name");
  if (depth > kMaxNesting) fail(name.line, "joints nested deeper than " + std::to_string(kMaxNesting));
  if (name.text == "{") fail(name.line, "joint has no name");
  if (joints_.size() >= kMaxJoints) fail(name.line, "more than " + std::to_string(kMaxJoints) + " joints");
  const auto [seen, fresh] = joint_lines_.emplace(std::string(name.text), name.line);
  if (!fresh)
    fail(name.line, "duplicate joint name '" + std::string(name.text) + "' (first on line " +
                        std::to_string(seen->second) + ")");
  expect_keyword("{");
  const size_t index = joints_.size();
  joints_.push_back({});
  joints_[index].name = std::string(name.text);
  joints_[index].parent = parent;
  bool have_offset = false, have_channels = false;
  for (;;) {
    const Word w = expect_word("'}'");
    if (w.text == "}") break;
    if (equals_ignoring_case(w.text, "OFFSET")) {
      if (have_offset) fail(w.line, "second OFFSET for joint '" + joints_[index].name + "'");
      joints_[index].offset = read_offset();
      have_offset = true;
    } else if (equals_ignoring_case(w.text, "CHANNELS")) {
      if (have_channels) fail(w.line, "second CHANNELS for joint '" + joints_[index].name + "'");
      read_channels(joints_[index]);
      have_channels = true;
    } else if (equals_ignoring_case(w.text, "JOINT")) {
      read_joint(int32_t(index), depth + 1);
    } else if (equals_ignoring_case(w.text, "End")) {
      read_end_site();
    } else {
      fail(w.line, "unexpected " + quoted(w.text) + " in joint '" + joints_[index].name + "'");
    }
  }
  if (!have_offset) fail(name.line, "joint '" + joints_[index].name + "' has no OFFSET");
}

BvhParser::Word BvhParser::value_after(const char* label, const char* label_without_colon) {
  const Word w = expect_word(label);
  if (equals_ignoring_case(w.text, label)) return expect_word(label);
  if (equals_ignoring_case(w.text, label_without_colon)) {
    expect_keyword(":");
    return expect_word(label);
  }
  const size_t n = std::strlen(label);
  if (w.text.size() > n && equals_ignoring_case(w.text.substr(0, n), label))
    return {w.text.substr(n), w.line};
  fail(w.line, std::string("expected '") + label + "', found " + quoted(w.text));
}

void BvhParser::read_motion_header() {
  const Word frames = value_after("Frames:", "Frames");
  frames_ = count(frames, "Frames");
  if (frames_ < 1) fail(frames.line, "a clip needs at least one frame");
  check_clip_size(joints_.size(), frames_, text_.size(), source_ + ":" + std::to_string(frames.line));
  expect_keyword("Frame");
  const Word time = value_after("Time:", "Time");
  const double seconds = number(time);
  if (!(seconds > 0)) fail(time.line, "Frame Time must be positive");
  sample_rate_ = 1.0 / seconds;
  const double whole = std::round(sample_rate_);
  if (whole >= 1 && std::fabs(sample_rate_ - whole) <= kRateSnapTolerance * sample_rate_)
    sample_rate_ = whole;
  if (!(sample_rate_ <= kMaxSampleRate))
    fail(time.line, "Frame Time gives " + std::to_string(sample_rate_) +
                        " frames per second, more than the limit of " + std::to_string(kMaxSampleRate));
  // The rest of the Frame Time line must be empty.
  while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
  if (pos_ < text_.size() && text_[pos_] != '\n') fail(line_, "unexpected text after Frame Time");
}

void BvhParser::read_frames(RawClip& clip) {
  std::vector<double> values(num_values_);
  for (uint32_t f = 0; f < frames_; ++f) {
    if (num_values_ == 0) {  // no channels at all: frame lines are empty
      set_frame(clip, f, values);
      continue;
    }
    // Move to the start of the next non-blank line.
    for (;;) {
      while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
      if (pos_ < text_.size() && text_[pos_] == '\n') {
        ++pos_;
        ++line_;
        continue;
      }
      break;
    }
    if (pos_ >= text_.size())
      fail(line_, "file ends after " + std::to_string(f) + " of " + std::to_string(frames_) +
                      " frames (truncated?)");
    for (size_t v = 0; v < num_values_; ++v) {
      while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
      const size_t start = pos_;
      while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
      if (pos_ == start)
        fail(line_, "frame " + std::to_string(f) + " has " + std::to_string(v) + " values, expected " +
                        std::to_string(num_values_));
      values[v] = number({text_.substr(start, pos_ - start), line_});
    }
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] != '\n')
      fail(line_, "frame " + std::to_string(f) + " has more than the " + std::to_string(num_values_) +
                      " values its CHANNELS declare");
    set_frame(clip, f, values);
  }
  // Only blank space may follow the last frame.
  for (; pos_ < text_.size(); ++pos_) {
    if (text_[pos_] == '\n') {
      ++line_;
    } else if (!is_blank(text_[pos_])) {
      fail(line_, "more frame lines than 'Frames: " + std::to_string(frames_) + "' declares");
    }
  }
}

void BvhParser::set_frame(RawClip& clip, uint32_t frame, const std::vector<double>& values) const {
  static constexpr Vec3d kAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
  for (size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    // T(offset) · C1 · C2 · ...: a translation channel moves along the axes as
    // rotated by the rotation channels listed before it.
    Quatd rotation = Quatd::identity();
    Vec3d translation = joint.offset;
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const Channel ch = joint.channels[c];
      const double value = values[joint.first_value + c];
      const Vec3d axis = kAxes[axis_of(ch)];
      if (is_rotation(ch)) {
        rotation = rotation * from_axis_angle(axis, value * kRadiansPerDegree);
      } else {
        translation = translation + rotate(rotation, axis * value);
      }
    }
    clip.rotations[j][frame] = normalize(rotation);
    clip.translations[j][frame] = translation;
  }
}

RawClip BvhParser::parse() {
  check_line_lengths();
  expect_keyword("HIERARCHY");
  for (;;) {
    const Word w = expect_word("'ROOT' or 'MOTION'");
    if (equals_ignoring_case(w.text, "MOTION")) break;
    if (!equals_ignoring_case(w.text, "ROOT"))
      fail(w.line, "expected 'ROOT' or 'MOTION', found " + quoted(w.text));
    read_joint(kNoParent, 1);
  }
  if (joints_.empty()) fail(line_, "no ROOT before MOTION");
  read_motion_header();

  RawClip clip;
  clip.name = stem_of(source_);
  clip.sample_rate = sample_rate_;
  clip.num_samples = uint32_t(frames_);
  const size_t n = joints_.size();
  Skeleton& s = clip.skeleton;
  for (const Joint& joint : joints_) {
    s.names.push_back(joint.name);
    s.parents.push_back(joint.parent);
    s.bind_pose.push_back({Quatd::identity(), joint.offset, {1, 1, 1}});
    s.vertex_distance.push_back(kBvhVertexDistance);
    bool rotates = false, moves = false;
    for (const Channel c : joint.channels) (is_rotation(c) ? rotates : moves) = true;
    clip.has_rotation.push_back(rotates);
    clip.has_translation.push_back(moves);
    clip.has_scale.push_back(false);
  }
  clip.rotations.assign(n, std::vector<Quatd>(frames_));
  clip.translations.resize(n);
  for (size_t j = 0; j < n; ++j) clip.translations[j].resize(frames_);
  clip.scales.assign(n, std::vector<Vec3d>(frames_, Vec3d{1, 1, 1}));
  read_frames(clip);
  clip.validate(source_);
  return clip;
}

}  // namespace

RawClip parse_bvh(std::string_view text, const std::string& source_name) {
  return BvhParser(text, source_name).parse();
}

RawClip read_bvh(const std::string& path) { return parse_bvh(read_text_file(path), path); }

}  // namespace vela
