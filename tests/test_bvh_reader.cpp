// The BVH reader: forward kinematics of what it reads against an independent
// computation with 4x4 matrices straight from the text, real CMU files, and
// hostile input.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "data_dir.h"
#include "text_edits.h"
#include "vela/error.h"
#include "vela/hierarchy.h"
#include "vela/readers.h"

namespace vela {
namespace {

// ---- an independent model: homogeneous matrices ---------------------------

using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 identity4() {
  Mat4 m{};
  for (int i = 0; i < 4; ++i) m[i][i] = 1;
  return m;
}
Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
Mat4 translation(double x, double y, double z) {
  Mat4 m = identity4();
  m[0][3] = x;
  m[1][3] = y;
  m[2][3] = z;
  return m;
}
// Right-handed rotation about axis 0/1/2 by `degrees`, for column vectors.
Mat4 rotation(int axis, double degrees) {
  const double a = degrees * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  Mat4 m = identity4();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m[i][i] = c;
  m[i][j] = -s;
  m[j][i] = s;
  m[j][j] = c;
  return m;
}
// The BVH definition of a channel: "Xrotation" etc. as a matrix.
Mat4 channel_matrix(const std::string& name, double value) {
  const int axis = name[0] - 'X';
  if (name.substr(1) == "rotation") return rotation(axis, value);
  Mat4 t = identity4();
  t[axis][3] = value;
  return t;
}

// World positions of all joints from the reader's local transforms.
std::vector<Vec3d> object_positions(const RawClip& clip, uint32_t frame) {
  std::vector<Transformd> local(clip.num_joints()), object(clip.num_joints());
  for (size_t j = 0; j < clip.num_joints(); ++j) local[j] = clip.local(j, frame);
  local_to_object<double>(clip.skeleton.parents, local, object);
  std::vector<Vec3d> p;
  for (const Transformd& t : object) p.push_back(t.translation);
  return p;
}

void expect_near(Vec3d a, const Mat4& m, double tolerance, const std::string& what) {
  EXPECT_NEAR(a.x, m[0][3], tolerance) << what;
  EXPECT_NEAR(a.y, m[1][3], tolerance) << what;
  EXPECT_NEAR(a.z, m[2][3], tolerance) << what;
}

// ---- a small hand-written file ---------------------------------------------

// CRLF, tabs, two roots, mixed channel orders, a joint without channels, a
// rotation listed before a position, an End Site.
const std::string kSmall =
    "HIERARCHY\r\n"
    "ROOT Hips\r\n"
    "{\r\n"
    "\tOFFSET 1 2 3\r\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\r\n"
    "\tJOINT Chest\r\n"
    "\t{\r\n"
    "\t\tOFFSET 0 10 0\r\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\r\n"
    "\t\tJOINT Head\r\n"
    "\t\t{\r\n"
    "\t\t\tOFFSET 0 5 1\r\n"
    "\t\t\tCHANNELS 2 Yrotation Zposition\r\n"
    "\t\t\tEnd Site\r\n"
    "\t\t\t{\r\n"
    "\t\t\t\tOFFSET 0 3 0\r\n"
    "\t\t\t}\r\n"
    "\t\t}\r\n"
    "\t}\r\n"
    "\tJOINT Leg\r\n"
    "\t{\r\n"
    "\t\tOFFSET 2 -8 0\r\n"
    "\t}\r\n"
    "}\r\n"
    "ROOT Prop\r\n"
    "{\r\n"
    "\tOFFSET 0 0 0\r\n"
    "\tCHANNELS 3 Zposition Xrotation Xposition\r\n"
    "}\r\n"
    "MOTION\r\n"
    "Frames: 2\r\n"
    "Frame Time: 0.0333333\r\n"
    "0.5 -1 2\t30 -45 10   20 5 -60   90 .25   7 33 -2.5 \r\n"
    "-3 4 0.125 170 80 -100 -15 25 35 -30 -1e1 1 -90 4\r\n";

struct SmallFrame {
  double v[14];
};

// The known answer: each joint's matrix is T(OFFSET) · channel matrices in order.
std::vector<Mat4> small_world(const SmallFrame& f) {
  const Mat4 hips = translation(1, 2, 3) * channel_matrix("Xposition", f.v[0]) *
                    channel_matrix("Yposition", f.v[1]) * channel_matrix("Zposition", f.v[2]) *
                    channel_matrix("Zrotation", f.v[3]) * channel_matrix("Yrotation", f.v[4]) *
                    channel_matrix("Xrotation", f.v[5]);
  const Mat4 chest = hips * translation(0, 10, 0) * channel_matrix("Xrotation", f.v[6]) *
                     channel_matrix("Yrotation", f.v[7]) * channel_matrix("Zrotation", f.v[8]);
  const Mat4 head = chest * translation(0, 5, 1) * channel_matrix("Yrotation", f.v[9]) *
                    channel_matrix("Zposition", f.v[10]);
  const Mat4 leg = hips * translation(2, -8, 0);
  const Mat4 prop = channel_matrix("Zposition", f.v[11]) * channel_matrix("Xrotation", f.v[12]) *
                    channel_matrix("Xposition", f.v[13]);
  return {hips, chest, head, leg, prop};
}

TEST(BvhReader, SmallFileMatchesMatrixForwardKinematics) {
  const RawClip c = parse_bvh(kSmall, "dir/small.bvh");
  EXPECT_EQ(c.name, "small");
  ASSERT_EQ(c.num_joints(), 5u);  // the End Site is not a joint
  EXPECT_EQ(c.skeleton.names, (std::vector<std::string>{"Hips", "Chest", "Head", "Leg", "Prop"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int32_t>{kNoParent, 0, 1, 0, kNoParent}));
  EXPECT_EQ(c.skeleton.num_roots(), 2u);
  EXPECT_EQ(c.num_samples, 2u);
  EXPECT_EQ(c.sample_rate, 30.0);  // 1 / 0.0333333, snapped
  EXPECT_EQ(c.has_rotation, (std::vector<bool>{true, true, true, false, true}));
  EXPECT_EQ(c.has_translation, (std::vector<bool>{true, false, true, false, true}));
  EXPECT_EQ(c.has_scale, (std::vector<bool>(5, false)));
  EXPECT_EQ(c.skeleton.bind_pose[3].translation.y, -8.0);
  EXPECT_EQ(c.skeleton.vertex_distance[0], 3.0);
  EXPECT_EQ(c.scales[2][1].y, 1.0);
  const SmallFrame frames[2] = {{{0.5, -1, 2, 30, -45, 10, 20, 5, -60, 90, .25, 7, 33, -2.5}},
                                {{-3, 4, 0.125, 170, 80, -100, -15, 25, 35, -30, -1e1, 1, -90, 4}}};
  for (uint32_t f = 0; f < 2; ++f) {
    const std::vector<Vec3d> got = object_positions(c, f);
    const std::vector<Mat4> want = small_world(frames[f]);
    for (size_t j = 0; j < 5; ++j)
      expect_near(got[j], want[j], 1e-12, "frame " + std::to_string(f) + " " + c.skeleton.names[j]);
    // Rotations too: the reader's rotation applied to the axes = the matrix columns.
    std::vector<Transformd> local(5), object(5);
    for (size_t j = 0; j < 5; ++j) local[j] = c.local(j, f);
    local_to_object<double>(c.skeleton.parents, local, object);
    for (size_t j = 0; j < 5; ++j)
      for (int axis = 0; axis < 3; ++axis) {
        Vec3d e;
        e[axis] = 1;
        const Vec3d r = rotate(object[j].rotation, e);
        for (int row = 0; row < 3; ++row) EXPECT_NEAR(r[row], want[j][row][axis], 1e-12);
      }
  }
  // Hand-checkable: root position is OFFSET + position channels.
  EXPECT_EQ(c.translations[0][0].x, 1.5);
  EXPECT_EQ(c.translations[0][0].y, 1.0);
  EXPECT_EQ(c.translations[0][0].z, 5.0);
}

TEST(BvhReader, FrameTimeThatIsNotNearlyWholeIsKept) {
  std::string text = kSmall;
  text.replace(text.find("0.0333333"), 9, "0.03");
  EXPECT_NEAR(parse_bvh(text, "t.bvh").sample_rate, 100.0 / 3.0, 1e-12);
}

using testing::with;

std::string bvh_error(const std::string& text) { return testing::parse_error_of(parse_bvh, text, "t.bvh"); }

TEST(BvhReader, MalformedVariantsNameFileLineAndProblem) {
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"Yrotation Zposition", "Wrotation Zposition", "t.bvh:13: unknown channel 'Wrotation'"},
      {"CHANNELS 2 Yrotation Zposition", "CHANNELS 7 Yrotation Zposition",
       "t.bvh:13: joint 'Head' has 7 channels"},
      {"CHANNELS 2 Yrotation Zposition", "CHANNELS 2 Yrotation Yrotation",
       "t.bvh:13: channel 'Yrotation' listed twice"},
      {"CHANNELS 2 Yrotation Zposition", "CHANNELS 1.5 Yrotation",
       "t.bvh:13: expected a whole number for CHANNELS"},
      {"7 33 -2.5 \r\n", "7 33 \r\n", "t.bvh:33: frame 0 has 13 values, expected 14"},
      {"7 33 -2.5 \r\n", "7 33 -2.5 8\r\n", "t.bvh:33: frame 0 has more than the 14 values"},
      {"Frames: 2", "Frames: 3", "t.bvh:35: file ends after 2 of 3 frames"},
      {"Frames: 2", "Frames: 1", "t.bvh:34: more frame lines than 'Frames: 1' declares"},
      {"Frames: 2", "Frames: 0", "t.bvh:31: a clip needs at least one frame"},
      {"Frames: 2", "Frames: 4000000000", "t.bvh:31: 4000000000 samples exceed the limit"},
      {"Frames: 2", "Frames: 10000000", "more values than the file's"},
      {"Frames: 2", "Frames: -2", "t.bvh:31: expected a whole number for Frames"},
      {"Frames: 2", "Frames 2", "t.bvh:31: expected ':', found '2'"},
      {"Frame Time: 0.0333333", "Frame Time: 0", "t.bvh:32: Frame Time must be positive"},
      {"Frame Time: 0.0333333", "Frame Time: 1e-9", "t.bvh:32: Frame Time gives"},
      {"Frame Time: 0.0333333", "Frame Time: 0.03 x", "t.bvh:32: unexpected text after Frame Time"},
      {"Frame Time: 0.0333333", "Frame Tim: 0.03", "t.bvh:32: expected 'Time:', found 'Tim:'"},
      {"90 .25", "90 nan", "t.bvh:33: value 'nan' is not finite"},
      {"90 .25", "90 1.2.5", "t.bvh:33: '1.2.5' is not a number"},
      {"90 .25", "90 1e400", "t.bvh:33: '1e400' is not a number"},
      {"\t\tOFFSET 2 -8 0\r\n", "", "t.bvh:20: joint 'Leg' has no OFFSET"},
      {"OFFSET 0 10 0", "OFFSET 0 10", "t.bvh:9: 'CHANNELS' is not a number"},
      {"JOINT Leg", "JOINT Chest", "t.bvh:20: duplicate joint name 'Chest' (first on line 6)"},
      {"HIERARCHY", "HIERARCHIE", "t.bvh:1: expected 'HIERARCHY', found 'HIERARCHIE'"},
      {"End Site", "End Zone", "t.bvh:14: expected 'Site', found 'Zone'"},
      {"\t\t\t\tOFFSET 0 3 0", "\t\t\t\tOFFSET 0 3 0 CHANNELS",
       "t.bvh:16: unexpected 'CHANNELS' in an End Site"},
      {"\tJOINT Chest", "\tJOINTS Chest", "t.bvh:6: unexpected 'JOINTS' in joint 'Hips'"},
      {"ROOT Prop", "JOINT Prop", "t.bvh:25: expected 'ROOT' or 'MOTION', found 'JOINT'"},
      {"MOTION", "MOTIONS", "t.bvh:30: expected 'ROOT' or 'MOTION', found 'MOTIONS'"},
  };
  for (const Case& c : cases) {
    const std::string message = bvh_error(with(kSmall, c.from, c.to));
    EXPECT_NE(message.find(c.message), std::string::npos) << "variant: " << c.to << "\n got: " << message;
  }
  EXPECT_NE(bvh_error(kSmall.substr(0, kSmall.find("MOTION")))
                .find("expected 'ROOT' or 'MOTION', found end of file"),
            std::string::npos);
  EXPECT_NE(bvh_error("HIERARCHY\nMOTION\nFrames: 1\nFrame Time: 1\n\n").find("no ROOT before MOTION"),
            std::string::npos);
}

TEST(BvhReader, DeepNestingAndLongLinesAreRejected) {
  std::string deep = "HIERARCHY\n";
  for (int i = 0; i < 2000; ++i)
    deep += (i ? "JOINT j" : "ROOT j") + std::to_string(i) + "\n{\nOFFSET 0 0 0\n";
  EXPECT_NE(bvh_error(deep).find("joints nested deeper than 1024"), std::string::npos) << bvh_error(deep);
  // Exactly at the limit is fine.
  std::string ok = "HIERARCHY\n";
  for (size_t i = 0; i < kMaxNesting; ++i)
    ok += (i ? "JOINT j" : "ROOT j") + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
  for (size_t i = 0; i < kMaxNesting; ++i) ok += "}\n";
  ok += "\nMOTION\nFrames: 1\nFrame Time: 1\n\n";
  EXPECT_EQ(parse_bvh(ok, "ok").num_joints(), kMaxNesting);

  std::string long_line =
      with(kSmall, "7 33 -2.5 \r\n", "7 33 -2.5" + std::string(kMaxLineBytes, ' ') + "\r\n");
  EXPECT_NE(bvh_error(long_line).find("t.bvh:33: line longer than"), std::string::npos);
}

TEST(BvhReader, EveryTruncationThrowsOrReadsAPrefixSafely) {
  // Up to the start of the last value every prefix is incomplete; after it, a
  // shorter last number ("4" of "4") is a valid file. Nothing may crash.
  const size_t last_value = kSmall.rfind(" 4\r\n") + 1;
  for (size_t n = 0; n < kSmall.size(); ++n) {
    try {
      parse_bvh(std::string_view(kSmall).substr(0, n), "cut");
      EXPECT_GT(n, last_value) << "prefix of " << n << " bytes was accepted";
    } catch (const Error&) {
    }
  }
}

// ---- the shared CMU files ------------------------------------------------

struct ParsedText {
  std::vector<std::array<double, 3>> offsets;  // joints only, End Sites skipped
  std::vector<std::vector<std::string>> channels;
  std::vector<std::vector<double>> frames;
};

// Reads offsets and frame values with a plain stream, independently of the reader.
ParsedText parse_plainly(const std::string& text) {
  ParsedText p;
  std::istringstream in(text);
  std::string word;
  bool end_site = false;
  while (in >> word) {
    if (word == "End") end_site = true;
    if (word == "OFFSET") {
      std::array<double, 3> o;
      in >> o[0] >> o[1] >> o[2];
      if (!end_site) p.offsets.push_back(o);
      end_site = false;
    }
    if (word == "CHANNELS") {
      size_t n;
      in >> n;
      p.channels.emplace_back(n);
      for (std::string& c : p.channels.back()) in >> c;
    }
    if (word == "Time:") break;
  }
  double frame_time;
  in >> frame_time;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream values(line);
    std::vector<double> v;
    for (double x; values >> x;) v.push_back(x);
    if (!v.empty()) p.frames.push_back(v);
  }
  return p;
}

TEST(BvhReader, SharedFilesLoadAndMatchMatrixForwardKinematics) {
  VELA_REQUIRE_DATA();
  const std::vector<std::string> files = testing::data_files("bvh", ".bvh");
  ASSERT_EQ(files.size(), 2u);
  const uint32_t expected_frames[2] = {994, 1247};
  for (size_t i = 0; i < files.size(); ++i) {
    SCOPED_TRACE(files[i]);
    const RawClip c = read_bvh(files[i]);
    ASSERT_EQ(c.num_joints(), 31u);
    EXPECT_EQ(c.num_samples, expected_frames[i]);
    EXPECT_EQ(c.sample_rate, 120.0);
    EXPECT_EQ(c.skeleton.names[0], "Hips");
    EXPECT_EQ(c.skeleton.names[1], "LHipJoint");
    EXPECT_EQ(c.skeleton.parents[2], 1);
    EXPECT_EQ(c.skeleton.num_roots(), 1u);
    EXPECT_TRUE(c.has_translation[0]);
    EXPECT_FALSE(c.has_translation[1]);
    EXPECT_NO_THROW(c.validate(files[i]));

    const ParsedText p = parse_plainly(read_text_file(files[i]));
    ASSERT_EQ(p.offsets.size(), 31u);
    ASSERT_EQ(p.channels.size(), 31u);
    ASSERT_EQ(p.frames.size(), expected_frames[i]);
    for (const uint32_t f : {0u, expected_frames[i] / 2, expected_frames[i] - 1}) {
      const std::vector<double>& v = p.frames[f];
      ASSERT_EQ(v.size(), 6u + 3u * 30u);
      // The root: position channels (OFFSET is zero here), then Z Y X rotations.
      EXPECT_EQ(c.translations[0][f].x, v[0] + p.offsets[0][0]);
      EXPECT_EQ(c.translations[0][f].z, v[2] + p.offsets[0][2]);
      // Every joint: T(OFFSET) times its channels' matrices, in the order listed
      // (the arms of these files use Z X Y, the rest Z Y X).
      std::vector<Mat4> world(31);
      size_t k = 0;
      for (size_t j = 0; j < 31; ++j) {
        Mat4 local = translation(p.offsets[j][0], p.offsets[j][1], p.offsets[j][2]);
        for (const std::string& channel : p.channels[j]) local = local * channel_matrix(channel, v[k++]);
        const int32_t parent = c.skeleton.parents[j];
        world[j] = parent < 0 ? local : world[size_t(parent)] * local;
      }
      const std::vector<Vec3d> got = object_positions(c, f);
      for (size_t j = 0; j < 31; ++j) expect_near(got[j], world[j], 1e-9, c.skeleton.names[j]);
    }
  }
}

}  // namespace
}  // namespace vela
