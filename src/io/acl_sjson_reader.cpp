// Reader for ACL's raw clip files (`*.acl.sjson`, versions 1 to 5).
//
// The layout (see ACL's format_reference.acl.sjson) is
//   version = N
//   clip = { name num_samples sample_rate is_binary_exact ... }
//   settings = { ... }                       (optional, skipped)
//   bones = [ { name parent vertex_distance bind_rotation bind_translation bind_scale } ... ]
//   tracks = [ { name rotations translations scales } ... ]
// Keys inside an object come in any order; top-level sections too (a section that
// needs an earlier one is skipped and read once the others are known). Every error
// names the file and the line of the offending token.
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/sjson_lexer.h"
#include "vela/error.h"
#include "vela/readers.h"

namespace vela {
namespace {

using io::LexerState;
using io::quoted;
using io::Token;
using io::TokenKind;

constexpr double kDefaultVertexDistance = 3.0;  // ACL's default virtual-vertex distance (cm)
constexpr uint32_t kMaxVersion = 5;

struct Bone {
  std::string name;
  std::string parent;
  uint32_t line = 0;         // of its '{'
  uint32_t parent_line = 0;  // of its parent's name
  Transformd bind;
  double vertex_distance = kDefaultVertexDistance;
};

// One entry of `tracks`, read before we know which bone it belongs to (its name
// may come last).
struct Track {
  std::vector<Quatd> rotations;
  std::vector<Vec3d> translations;
  std::vector<Vec3d> scales;
  bool has_rotations = false, has_translations = false, has_scales = false;
};

// A problem found inside an object whose name is not known yet.
struct Deferred {
  uint32_t line = 0;
  std::string what;
  bool set() const { return line != 0; }
};

std::string stem_of(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  for (const char* suffix : {".acl.sjson", ".sjson"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
      name.resize(name.size() - s.size());
      break;
    }
  }
  return name;
}

class AclParser {
 public:
  AclParser(std::string_view text, const std::string& source)
      : lex_(text, source), source_(source), text_bytes_(text.size()) {}

  RawClip parse();

 private:
  [[noreturn]] void fail(uint32_t line, const std::string& what) const { lex_.fail(line, what); }
  [[noreturn]] void unexpected(const Token& t, const std::string& expected) const {
    fail(t.line, "expected " + expected + ", found " +
                     (t.kind == TokenKind::kEnd ? std::string("end of file (truncated?)")
                                                : std::string(io::describe(t.kind)) + " " + quoted(t.text)));
  }
  Token expect(TokenKind kind, const char* what) {
    const Token t = lex_.next();
    if (t.kind != kind) unexpected(t, what);
    return t;
  }

  // Calls on_member(key) for each `key = value` of the object that comes next;
  // on_member must consume the value. Duplicate keys are rejected.
  template <class OnMember>
  uint32_t read_object_after(const Token& open, OnMember&& on_member);
  template <class OnMember>
  uint32_t read_object(OnMember&& on_member) {
    return read_object_after(expect(TokenKind::kLBrace, "'{'"), on_member);
  }
  // Consumes elements of the array whose '[' was just read; on_element(token)
  // gets each element's first token and must consume the rest of it.
  template <class OnElement>
  void read_array_elements(OnElement&& on_element);

  void skip_value(size_t depth = 0);
  std::string read_string();
  double number_from(const Token& t) const;
  double read_number() { return number_from(lex_.next()); }
  bool read_bool();
  uint64_t read_count(const char* what);
  // A fixed-size array of numbers; `open` is its '[' (already read).
  template <size_t N>
  void read_numbers_after(const Token& open, double (&out)[N]);
  template <size_t N>
  void read_numbers(double (&out)[N]) {
    read_numbers_after(expect(TokenKind::kLBracket, "'['"), out);
  }
  // A quaternion, normalized; records (rather than throws) a length that is off.
  // `sample` is the sample index, or -1 for the bind rotation.
  Quatd to_rotation(const double (&v)[4], uint32_t line, int64_t sample, Deferred& problem) const;

  void read_version();
  void read_clip_header();
  void read_bones();
  Bone read_bone(const Token& open);
  void resolve_parents();
  void read_tracks();
  void read_track(const Token& open);
  template <class T, size_t N, class Convert>
  void read_samples(std::vector<T>& out, const char* what, Convert&& convert);

  RawClip build();

  io::SjsonLexer lex_;
  std::string source_;
  size_t text_bytes_;
  size_t depth_ = 0;

  std::optional<uint32_t> version_;
  bool have_clip_ = false, have_bones_ = false, have_tracks_ = false;
  std::string name_;
  bool have_name_ = false;
  uint32_t num_samples_ = 0;
  double sample_rate_ = 0;
  bool binary_exact_ = false;

  std::vector<Bone> bones_;
  std::vector<int32_t> parents_;
  std::unordered_map<std::string, int32_t> bone_index_;
  std::vector<std::optional<Track>> tracks_;  // per bone
};

template <class OnMember>
uint32_t AclParser::read_object_after(const Token& open, OnMember&& on_member) {
  if (++depth_ > kMaxNesting) fail(open.line, "nesting deeper than " + std::to_string(kMaxNesting));
  std::vector<std::string_view> seen;
  for (;;) {
    const Token key = lex_.next();
    if (key.kind == TokenKind::kRBrace) break;
    if (key.kind != TokenKind::kWord && key.kind != TokenKind::kString) unexpected(key, "a key or '}'");
    for (const std::string_view s : seen)
      if (s == key.text) fail(key.line, "duplicate key " + quoted(key.text));
    seen.push_back(key.text);
    expect(TokenKind::kAssign, "'=' after the key");
    on_member(key);
  }
  --depth_;
  return open.line;
}

template <class OnElement>
void AclParser::read_array_elements(OnElement&& on_element) {
  for (;;) {
    const Token t = lex_.next();
    if (t.kind == TokenKind::kRBracket) return;
    if (t.kind == TokenKind::kEnd) unexpected(t, "']'");
    on_element(t);
  }
}

void AclParser::skip_value(size_t depth) {
  const Token t = lex_.next();
  if (depth + depth_ > kMaxNesting) fail(t.line, "nesting deeper than " + std::to_string(kMaxNesting));
  switch (t.kind) {
    case TokenKind::kString:
    case TokenKind::kNumber:
    case TokenKind::kWord:
      return;
    case TokenKind::kLBracket:
      while (lex_.peek().kind != TokenKind::kRBracket) {
        if (lex_.peek().kind == TokenKind::kEnd) unexpected(lex_.next(), "']'");
        skip_value(depth + 1);
      }
      lex_.next();
      return;
    case TokenKind::kLBrace:
      for (;;) {
        const Token key = lex_.next();
        if (key.kind == TokenKind::kRBrace) return;
        if (key.kind != TokenKind::kWord && key.kind != TokenKind::kString) unexpected(key, "a key or '}'");
        expect(TokenKind::kAssign, "'=' after the key");
        skip_value(depth + 1);
      }
    default:
      unexpected(t, "a value");
  }
}

std::string AclParser::read_string() {
  return io::decode_string(expect(TokenKind::kString, "a string").text);
}

double AclParser::number_from(const Token& t) const {
  double v = 0;
  if (t.kind == TokenKind::kNumber) {
    if (!io::parse_double(t.text, v)) fail(t.line, quoted(t.text) + " is not a number");
  } else if (t.kind == TokenKind::kString && binary_exact_) {
    if (!io::parse_binary_exact(t.text, v))
      fail(t.line, quoted(t.text) + " is not a binary-exact value (1 to 16 hexadecimal digits)");
  } else {
    unexpected(t, "a number");
  }
  if (!std::isfinite(v)) fail(t.line, "value " + quoted(t.text) + " is not finite");
  return v;
}

bool AclParser::read_bool() {
  const Token t = lex_.next();
  if (t.kind == TokenKind::kWord && t.text == "true") return true;
  if (t.kind == TokenKind::kWord && t.text == "false") return false;
  unexpected(t, "true or false");
}

uint64_t AclParser::read_count(const char* what) {
  const Token t = lex_.next();
  double v = 0;
  if (t.kind != TokenKind::kNumber || !io::parse_double(t.text, v))
    unexpected(t, std::string("a count for ") + what);
  if (!(v >= 0) || v != std::floor(v) || v > 1e18)
    fail(t.line, std::string(what) + " = " + quoted(t.text) + " is not a whole number");
  return uint64_t(v);
}

template <size_t N>
void AclParser::read_numbers_after(const Token& open, double (&out)[N]) {
  for (size_t i = 0; i < N; ++i) {
    const Token t = lex_.next();
    if (t.kind == TokenKind::kRBracket)
      fail(t.line, "expected " + std::to_string(N) + " values, found " + std::to_string(i));
    out[i] = number_from(t);
  }
  const Token close = lex_.next();
  if (close.kind != TokenKind::kRBracket) {
    if (close.kind == TokenKind::kEnd) unexpected(close, "']'");
    fail(close.line, "expected " + std::to_string(N) + " values in the array opened on line " +
                         std::to_string(open.line) + ", found more");
  }
}

Quatd AclParser::to_rotation(const double (&v)[4], uint32_t line, int64_t sample, Deferred& problem) const {
  const Quatd q{v[0], v[1], v[2], v[3]};
  const double len = length(q);
  if (std::fabs(len - 1.0) <= kUnitQuatTolerance) return q * (1.0 / len);
  if (!problem.set()) {
    problem.line = line;
    problem.what = (sample < 0 ? std::string("bind_rotation") : "rotation sample " + std::to_string(sample)) +
                   " is not a unit quaternion (length " + std::to_string(len) + ", tolerance " +
                   std::to_string(kUnitQuatTolerance) + ")";
  }
  return q;
}

void AclParser::read_version() {
  const Token t = lex_.peek();
  const uint64_t v = read_count("version");
  if (v < 1 || v > kMaxVersion)
    fail(t.line, "unsupported ACL file version " + std::to_string(v) + " (vela reads versions 1 to 5)");
  version_ = uint32_t(v);
}

void AclParser::read_clip_header() {
  std::optional<uint64_t> samples;
  std::optional<Token> rate;  // read once is_binary_exact is known, which may come later
  uint32_t samples_line = 0;
  const uint32_t line = read_object([&](const Token& key) {
    if (key.text == "name") {
      name_ = read_string();
      have_name_ = true;
    } else if (key.text == "num_samples") {
      samples_line = lex_.peek().line;
      samples = read_count("num_samples");
    } else if (key.text == "sample_rate") {
      rate = lex_.next();
    } else if (key.text == "is_binary_exact") {
      binary_exact_ = read_bool();
    } else if (key.text == "additive_format") {
      const Token t = lex_.peek();
      const std::string format = read_string();
      if (format != "none" && format != "None")
        fail(t.line, "additive clips (additive_format = \"" + format + "\") are not supported");
    } else {
      skip_value();  // error_threshold (v1), additive base description, future fields
    }
  });
  if (!samples) fail(line, "clip has no num_samples");
  if (!rate) fail(line, "clip has no sample_rate");
  if (*samples < 1) fail(samples_line, "num_samples must be at least 1");
  if (*samples > kMaxSamples)
    fail(samples_line, "num_samples = " + std::to_string(*samples) + " exceeds the limit of " +
                           std::to_string(kMaxSamples));
  const double rate_value = number_from(*rate);
  if (!(rate_value > 0.0) || rate_value > kMaxSampleRate)
    fail(rate->line, "sample_rate must be in (0, " + std::to_string(kMaxSampleRate) + "]");
  num_samples_ = uint32_t(*samples);
  sample_rate_ = rate_value;
  have_clip_ = true;
}

Bone AclParser::read_bone(const Token& open) {
  Bone bone;
  bool have_name = false, have_parent = false;
  Deferred problem;
  bone.line = read_object_after(open, [&](const Token& key) {
    if (key.text == "name") {
      bone.name = read_string();
      have_name = true;
    } else if (key.text == "parent") {
      bone.parent_line = lex_.peek().line;
      bone.parent = read_string();
      have_parent = true;
    } else if (key.text == "vertex_distance") {
      const Token t = lex_.peek();
      bone.vertex_distance = read_number();
      if (bone.vertex_distance < 0) fail(t.line, "vertex_distance must not be negative");
    } else if (key.text == "bind_rotation") {
      double v[4];
      const uint32_t line = lex_.peek().line;
      read_numbers(v);
      bone.bind.rotation = to_rotation(v, line, -1, problem);
    } else if (key.text == "bind_translation") {
      double v[3];
      read_numbers(v);
      bone.bind.translation = {v[0], v[1], v[2]};
    } else if (key.text == "bind_scale") {
      double v[3];
      read_numbers(v);
      bone.bind.scale = {v[0], v[1], v[2]};
    } else {
      skip_value();
    }
  });
  if (!have_name) fail(bone.line, "bone has no name");
  if (bone.name.empty()) fail(bone.line, "bone has an empty name");
  if (!have_parent) fail(bone.line, "bone '" + bone.name + "' has no parent (use parent = \"\" for a root)");
  if (problem.set()) fail(problem.line, "bone '" + bone.name + "': " + problem.what);
  return bone;
}

void AclParser::read_bones() {
  const Token open = expect(TokenKind::kLBracket, "'[' (the list of bones)");
  read_array_elements([&](const Token& first) {
    if (first.kind != TokenKind::kLBrace) unexpected(first, "'{' (a bone)");
    if (bones_.size() >= kMaxJoints) fail(first.line, "more than " + std::to_string(kMaxJoints) + " bones");
    bones_.push_back(read_bone(first));
  });
  if (bones_.empty()) fail(open.line, "clip has no bones (an ACL file without transform tracks)");
  resolve_parents();
  check_clip_size(bones_.size(), num_samples_, text_bytes_, source_ + ":" + std::to_string(open.line));
  tracks_.resize(bones_.size());
  have_bones_ = true;
}

void AclParser::resolve_parents() {
  const size_t n = bones_.size();
  bone_index_.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const auto [it, fresh] = bone_index_.emplace(bones_[i].name, int32_t(i));
    if (!fresh)
      fail(bones_[i].line, "duplicate bone name '" + bones_[i].name + "' (first on line " +
                               std::to_string(bones_[size_t(it->second)].line) + ")");
  }
  parents_.assign(n, kNoParent);
  for (size_t i = 0; i < n; ++i) {
    if (bones_[i].parent.empty()) continue;
    const auto it = bone_index_.find(bones_[i].parent);
    if (it == bone_index_.end())
      fail(bones_[i].parent_line,
           "unknown parent '" + bones_[i].parent + "' of bone '" + bones_[i].name + "'");
    parents_[i] = it->second;
  }
  for (size_t i = 0; i < n; ++i) {
    if (parents_[i] == kNoParent || size_t(parents_[i]) < i) continue;
    // The parent comes later: either the chain loops back (a cycle) or the file
    // lists a child before its parent, which ACL does not allow either.
    std::string chain = "'" + bones_[i].name + "'";
    int32_t p = parents_[i];
    for (size_t steps = 0; p != kNoParent && steps <= n; ++steps) {
      chain += " -> '" + bones_[size_t(p)].name + "'";
      if (size_t(p) == i) fail(bones_[i].parent_line, "bone hierarchy has a cycle: " + chain);
      p = parents_[size_t(p)];
    }
    fail(bones_[i].parent_line,
         "parent '" + bones_[i].parent + "' of bone '" + bones_[i].name + "' is listed after it (line " +
             std::to_string(bones_[size_t(parents_[i])].line) + "); parents must come before their children");
  }
}

template <class T, size_t N, class Convert>
void AclParser::read_samples(std::vector<T>& out, const char* what, Convert&& convert) {
  const Token open = expect(TokenKind::kLBracket, "'['");
  // Reserve no more than the text left could hold (a sample takes > 4 bytes).
  out.reserve(std::min<size_t>(num_samples_, lex_.remaining_bytes() / 4 + 1));
  read_array_elements([&](const Token& first) {
    if (first.kind != TokenKind::kLBracket) unexpected(first, "'[' (a sample)");
    if (out.size() == num_samples_)
      fail(first.line, std::string("more ") + what + " than the clip's num_samples (" +
                           std::to_string(num_samples_) + ")");
    double v[N];
    read_numbers_after(first, v);
    out.push_back(convert(v, first.line, out.size()));
  });
  if (out.size() != num_samples_)
    fail(lex_.state().line, std::string("the array opened on line ") + std::to_string(open.line) + " has " +
                                std::to_string(out.size()) + " " + what + ", the clip has " +
                                std::to_string(num_samples_) + " samples");
}

void AclParser::read_track(const Token& open) {
  Track track;
  std::string name;
  bool have_name = false;
  uint32_t name_line = 0;
  Deferred problem;
  const auto to_vec3 = [](const double(&v)[3], uint32_t, size_t) { return Vec3d{v[0], v[1], v[2]}; };
  const uint32_t line = read_object_after(open, [&](const Token& key) {
    if (key.text == "name") {
      name_line = lex_.peek().line;
      name = read_string();
      have_name = true;
    } else if (key.text == "rotations") {
      read_samples<Quatd, 4>(track.rotations, "rotations",
                             [&](const double(&v)[4], uint32_t at, size_t sample) {
                               return to_rotation(v, at, int64_t(sample), problem);
                             });
      track.has_rotations = true;
    } else if (key.text == "translations") {
      read_samples<Vec3d, 3>(track.translations, "translations", to_vec3);
      track.has_translations = true;
    } else if (key.text == "scales") {
      read_samples<Vec3d, 3>(track.scales, "scales", to_vec3);
      track.has_scales = true;
    } else {
      skip_value();
    }
  });
  if (!have_name) fail(line, "track has no name");
  const auto it = bone_index_.find(name);
  if (it == bone_index_.end()) fail(name_line, "track '" + name + "' names no bone");
  if (problem.set()) fail(problem.line, "bone '" + name + "' " + problem.what);
  std::optional<Track>& slot = tracks_[size_t(it->second)];
  if (slot) fail(name_line, "second track for bone '" + name + "'");
  slot = std::move(track);
}

void AclParser::read_tracks() {
  expect(TokenKind::kLBracket, "'[' (the list of tracks)");
  read_array_elements([&](const Token& first) {
    if (first.kind != TokenKind::kLBrace) unexpected(first, "'{' (a track)");
    read_track(first);
  });
  have_tracks_ = true;
}

RawClip AclParser::parse() {
  std::optional<LexerState> bones_at, tracks_at;
  std::vector<std::string_view> seen;
  for (;;) {
    const Token key = lex_.next();
    if (key.kind == TokenKind::kEnd) break;
    if (key.kind != TokenKind::kWord && key.kind != TokenKind::kString) unexpected(key, "a top-level key");
    for (const std::string_view s : seen)
      if (s == key.text) fail(key.line, "duplicate top-level key " + quoted(key.text));
    seen.push_back(key.text);
    if (key.text == "track_list")
      fail(key.line,
           "this is an ACL scalar track list ('track_list'); ACL scalar track lists are not skeletal "
           "clips, and vela reads only clips (with 'clip', 'bones' and 'tracks')");
    expect(TokenKind::kAssign, "'=' after the key");
    if (key.text == "version") {
      read_version();
    } else if (key.text == "clip") {
      read_clip_header();
    } else if (key.text == "bones" && !have_clip_) {
      bones_at = lex_.state();
      skip_value();
    } else if (key.text == "bones") {
      read_bones();
    } else if (key.text == "tracks" && !have_bones_) {
      tracks_at = lex_.state();
      skip_value();
    } else if (key.text == "tracks") {
      read_tracks();
    } else {
      skip_value();  // settings, base_tracks, future sections
    }
  }
  if (!version_) fail(1, "no 'version' (not an ACL clip file?)");
  if (!have_clip_) fail(1, "no 'clip' section (not an ACL clip file?)");
  if (bones_at) {
    lex_.restore(*bones_at);
    read_bones();
  }
  if (!have_bones_) fail(1, "no 'bones' section");
  if (tracks_at) {
    lex_.restore(*tracks_at);
    read_tracks();
  }
  if (!have_tracks_) fail(1, "no 'tracks' section");
  return build();
}

RawClip AclParser::build() {
  RawClip clip;
  clip.name = have_name_ ? name_ : stem_of(source_);
  clip.sample_rate = sample_rate_;
  clip.num_samples = num_samples_;
  const size_t n = bones_.size();
  Skeleton& s = clip.skeleton;
  s.parents = parents_;
  for (Bone& b : bones_) {
    s.names.push_back(std::move(b.name));
    s.bind_pose.push_back(b.bind);
    s.vertex_distance.push_back(b.vertex_distance);
  }
  clip.rotations.resize(n);
  clip.translations.resize(n);
  clip.scales.resize(n);
  clip.has_rotation.assign(n, false);
  clip.has_translation.assign(n, false);
  clip.has_scale.assign(n, false);
  for (size_t j = 0; j < n; ++j) {
    const Transformd& bind = s.bind_pose[j];
    Track* t = tracks_[j] ? &*tracks_[j] : nullptr;
    if (t && t->has_rotations) {
      clip.rotations[j] = std::move(t->rotations);
      clip.has_rotation[j] = true;
    } else {
      clip.rotations[j].assign(num_samples_, bind.rotation);
    }
    if (t && t->has_translations) {
      clip.translations[j] = std::move(t->translations);
      clip.has_translation[j] = true;
    } else {
      clip.translations[j].assign(num_samples_, bind.translation);
    }
    if (t && t->has_scales) {
      clip.scales[j] = std::move(t->scales);
      clip.has_scale[j] = true;
    } else {
      clip.scales[j].assign(num_samples_, bind.scale);
    }
  }
  clip.validate(source_);
  return clip;
}

}  // namespace

RawClip parse_acl_sjson(std::string_view text, const std::string& source_name) {
  return AclParser(text, source_name).parse();
}

RawClip read_acl_sjson(const std::string& path) { return parse_acl_sjson(read_text_file(path), path); }

}  // namespace vela
