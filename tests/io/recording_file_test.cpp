// Round trips of every stream through write_recording() and through the
// streaming RecordingWriter, the file's structure as the HDF5 C API (and so
// h5py and MATLAB) sees it, and the writer's argument checks.
// recording_cutoff_test.cpp kills writers; recording_errors_test.cpp has
// the rejected files.
#include "midhmi/io/recording_file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

// A session with every stream; values differ per sample and channel so that
// a row or column out of place shows.
Recording sample() {
  Recording r;
  r.subject = "S03";
  r.session = "session3";
  r.device = "armband v2 (4x16)";
  r.notes = "gr\u00fc\u00dfe: UTF-8 survives";

  EmgStream emg;  // 2500 rows: one full chunk of 2000 and a partial one
  emg.rate_hz = 2000.0;
  emg.layout = "2x4";
  emg.pitch_mm = 8.75;
  emg.data.resize(2500, 8);
  for (int i = 0; i < 2500; ++i) {
    emg.t.push_back(10.0 + i / 2000.0);
    for (int c = 0; c < 8; ++c) emg.data(i, c) = float(100.0 * std::sin(0.01 * i + c) + c);
  }
  r.emg = emg;

  ImuStream hand;
  hand.rate_hz = 400.0;
  hand.gravity = GravityMode::removed;
  hand.acc.resize(900, 3);
  hand.gyro.resize(900, 3);
  hand.quat.resize(900, 4);
  for (int i = 0; i < 900; ++i) {
    hand.t.push_back(10.0 + i / 400.0 + 1e-4);
    for (int k = 0; k < 3; ++k) {
      hand.acc(i, k) = 0.5 * k + 1e-3 * i;
      hand.gyro(i, k) = -0.25 * k + 1e-5 * i * i;
    }
    const double a = 0.002 * i;
    hand.quat.row(i) << std::cos(a), std::sin(a), 0.0, 0.0;
  }
  r.hand_imu = hand;

  ImuStream forearm;  // a device that gives only its orientation
  forearm.rate_hz = 100.0;
  forearm.quat.resize(120, 4);
  for (int i = 0; i < 120; ++i) {
    forearm.t.push_back(10.0 + i / 100.0);
    forearm.quat.row(i) << 1.0, 0.0, 1e-3 * i, 0.0;
  }
  r.forearm_imu = forearm;

  ForceStream force;
  force.rate_hz = 10.0;
  for (int i = 0; i < 37; ++i) {
    force.t.push_back(10.05 + i / 10.0);
    force.value.push_back(2.5 + 0.125 * i);
  }
  r.force = force;

  MocapStream mocap;
  mocap.rate_hz = 100.0;
  mocap.position.resize(250, 3);
  mocap.quat.resize(250, 4);
  for (int i = 0; i < 250; ++i) {
    mocap.t.push_back(10.0 + i / 100.0);
    mocap.position.row(i) << 0.1 * i, -0.2, 1.0 + 1e-3 * i;
    mocap.quat.row(i) << 0.0, 0.0, 0.0, 1.0;
  }
  r.mocap = mocap;

  LabelStream labels;
  labels.names = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};
  labels.t_start = {10.0, 11.0, 12.5, 13.0, 14.0};
  labels.t_end = {11.0, 12.5, 12.5, 14.0, 14.2};
  labels.gesture = {0, 3, 7, 1, 0};
  r.labels = labels;

  TruthStream truth;
  for (int i = 0; i < 50; ++i) truth.t.push_back(10.0 + i / 20.0);
  Rows<double> stationary(50, 1), p(50, 3);
  for (int i = 0; i < 50; ++i) {
    stationary(i, 0) = i % 7 == 0 ? 1.0 : 0.0;
    p.row(i) << i, 2.0 * i, -0.5 * i;
  }
  truth.series["hand_stationary"] = stationary;
  truth.series["world_p_hand"] = p;
  truth.constants["q_offset"] = {0.5, 0.5, -0.5, 0.5};
  truth.constants["clock_offset_s"] = {0.0125};
  r.truth = truth;
  return r;
}

template <class T>
void expect_same(const Rows<T>& a, const Rows<T>& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  if (a.rows() == 0) return;  // an absent part: the column count is not stored
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_TRUE(a == b) << what;
}

// Every field, exactly: the file stores the same bits.
void expect_same(const Recording& a, const Recording& b) {
  EXPECT_EQ(a.subject, b.subject);
  EXPECT_EQ(a.session, b.session);
  EXPECT_EQ(a.device, b.device);
  EXPECT_EQ(a.notes, b.notes);
  EXPECT_EQ(streams_in(a), streams_in(b));
  if (a.emg && b.emg) {
    EXPECT_EQ(a.emg->t, b.emg->t);
    expect_same(a.emg->data, b.emg->data, "emg data");
    EXPECT_EQ(a.emg->rate_hz, b.emg->rate_hz);
    EXPECT_EQ(a.emg->layout, b.emg->layout);
    EXPECT_EQ(a.emg->pitch_mm, b.emg->pitch_mm);
  }
  for (const auto& [x, y] : {std::pair{&a.hand_imu, &b.hand_imu}, std::pair{&a.forearm_imu, &b.forearm_imu}}) {
    if (!*x || !*y) continue;
    EXPECT_EQ((*x)->t, (*y)->t);
    expect_same((*x)->acc, (*y)->acc, "acc");
    expect_same((*x)->gyro, (*y)->gyro, "gyro");
    expect_same((*x)->quat, (*y)->quat, "quat");
    EXPECT_EQ((*x)->rate_hz, (*y)->rate_hz);
    EXPECT_EQ((*x)->has_acc(), (*y)->has_acc());
    if ((*x)->has_acc()) {
      EXPECT_EQ((*x)->gravity, (*y)->gravity);
    }
  }
  if (a.force && b.force) {
    EXPECT_EQ(a.force->t, b.force->t);
    EXPECT_EQ(a.force->value, b.force->value);
    EXPECT_EQ(a.force->rate_hz, b.force->rate_hz);
  }
  if (a.mocap && b.mocap) {
    EXPECT_EQ(a.mocap->t, b.mocap->t);
    expect_same(a.mocap->position, b.mocap->position, "position");
    expect_same(a.mocap->quat, b.mocap->quat, "mocap quat");
    EXPECT_EQ(a.mocap->rate_hz, b.mocap->rate_hz);
  }
  if (a.labels && b.labels) {
    EXPECT_EQ(a.labels->t_start, b.labels->t_start);
    EXPECT_EQ(a.labels->t_end, b.labels->t_end);
    EXPECT_EQ(a.labels->gesture, b.labels->gesture);
    EXPECT_EQ(a.labels->names, b.labels->names);
  }
  if (a.truth && b.truth) {
    EXPECT_EQ(a.truth->t, b.truth->t);
    EXPECT_EQ(a.truth->constants, b.truth->constants);
    ASSERT_EQ(a.truth->series.size(), b.truth->series.size());
    for (const auto& [name, m] : a.truth->series) {
      ASSERT_TRUE(b.truth->series.count(name)) << name;
      expect_same(m, b.truth->series.at(name), name);
    }
  }
}

// Rows [first, first + n) of a matrix, as a block the writer takes.
template <class T>
Rows<T> slice(const Rows<T>& m, Eigen::Index first, Eigen::Index n) {
  if (m.rows() == 0) return Rows<T>();
  return m.middleRows(first, n);
}

// Writes `r` with the streaming writer, in irregular blocks, the streams
// interleaved and flushed now and then, as a recorder would.
void stream_out(const std::filesystem::path& path, const Recording& r) {
  RecordingWriter w(path, RecordingInfo{r.subject, r.session, r.device, r.notes});
  w.declare_emg(r.emg->channels(), r.emg->rate_hz, r.emg->layout, r.emg->pitch_mm);
  w.declare_imu("hand_imu", r.hand_imu->rate_hz, r.hand_imu->gravity, true, true, true);
  w.declare_imu("forearm_imu", r.forearm_imu->rate_hz, r.forearm_imu->gravity, false, false, true);
  w.declare_force(r.force->rate_hz);
  w.declare_mocap(r.mocap->rate_hz);
  w.declare_labels(r.labels->names);
  w.write_truth(*r.truth);
  const std::vector<Eigen::Index> sizes = {1, 7, 333, 1999, 2, 64, 1000};
  Eigen::Index emg = 0, hand = 0, forearm = 0, force = 0, mocap = 0, label = 0;
  for (std::size_t k = 0;; ++k) {
    const Eigen::Index b = sizes[k % sizes.size()];
    bool more = false;
    if (const Eigen::Index n = std::min(b, Eigen::Index(r.emg->size()) - emg); n > 0) {
      w.append_emg(std::span(r.emg->t).subspan(std::size_t(emg), std::size_t(n)), r.emg->data.middleRows(emg, n));
      emg += n;
      more = true;
    }
    for (auto [imu, at, name] :
         {std::tuple{&*r.hand_imu, &hand, "hand_imu"}, std::tuple{&*r.forearm_imu, &forearm, "forearm_imu"}}) {
      const Eigen::Index n = std::min(b / 3 + 1, Eigen::Index(imu->size()) - *at);
      if (n <= 0) continue;
      w.append_imu(name, std::span(imu->t).subspan(std::size_t(*at), std::size_t(n)), slice(imu->acc, *at, n),
                   slice(imu->gyro, *at, n), slice(imu->quat, *at, n));
      *at += n;
      more = true;
    }
    if (const Eigen::Index n = std::min<Eigen::Index>(2, Eigen::Index(r.force->size()) - force); n > 0) {
      w.append_force(std::span(r.force->t).subspan(std::size_t(force), std::size_t(n)),
                     std::span(r.force->value).subspan(std::size_t(force), std::size_t(n)));
      force += n;
      more = true;
    }
    if (const Eigen::Index n = std::min(b / 5 + 1, Eigen::Index(r.mocap->size()) - mocap); n > 0) {
      w.append_mocap(std::span(r.mocap->t).subspan(std::size_t(mocap), std::size_t(n)),
                     r.mocap->position.middleRows(mocap, n), r.mocap->quat.middleRows(mocap, n));
      mocap += n;
      more = true;
    }
    if (label < Eigen::Index(r.labels->size())) {
      const std::size_t i = std::size_t(label++);
      w.append_labels(std::span(r.labels->t_start).subspan(i, 1), std::span(r.labels->t_end).subspan(i, 1),
                      std::span(r.labels->gesture).subspan(i, 1));
      more = true;
    }
    if (k % 3 == 2) w.flush();
    if (!more) break;
  }
  w.close();
}

TEST(RecordingFile, WholeRoundTripIsExact) {
  test::TempDir dir("rec-whole");
  const Recording r = sample();
  write_recording(dir / "s.h5", r);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5.partial"));
  std::vector<std::string> warnings;
  const Recording back = read_recording(dir / "s.h5", &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  expect_same(r, back);
  EXPECT_EQ(back.hand_imu->gravity, GravityMode::removed);
  EXPECT_FALSE(back.forearm_imu->has_acc());
  EXPECT_FALSE(back.forearm_imu->has_gyro());
  EXPECT_EQ(back.forearm_imu->quat.rows(), 120);
  EXPECT_EQ(back.emg->data(2499, 7), r.emg->data(2499, 7));
  EXPECT_EQ(back.labels->at(12.0), 3);
  EXPECT_EQ(back.truth->constants.at("q_offset"), (std::vector<double>{0.5, 0.5, -0.5, 0.5}));
}

TEST(RecordingFile, StreamingRoundTripInBlocksIsExact) {
  test::TempDir dir("rec-stream");
  const Recording r = sample();
  stream_out(dir / "s.h5", r);
  std::vector<std::string> warnings;
  const Recording back = read_recording(dir / "s.h5", &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  expect_same(r, back);
  EXPECT_EQ(back.emg->size(), 2500u);
  EXPECT_EQ(back.labels->size(), 5u);
}

TEST(RecordingFile, AnyStreamMayBeAbsent) {
  test::TempDir dir("rec-absent");
  Recording r;
  r.subject = "S01";
  r.force = sample().force;
  write_recording(dir / "f.h5", r);
  const Recording back = read_recording(dir / "f.h5");
  EXPECT_EQ(streams_in(back), std::vector<std::string>{"force"});
  EXPECT_EQ(back.subject, "S01");
  EXPECT_EQ(back.notes, "");
  EXPECT_EQ(back.force->value, r.force->value);

  Recording none;
  write_recording(dir / "none.h5", none);
  EXPECT_TRUE(streams_in(read_recording(dir / "none.h5")).empty());
}

TEST(RecordingFile, EmptyStreamsRoundTrip) {
  test::TempDir dir("rec-empty");
  Recording r;
  r.emg = EmgStream{};
  r.emg->data.resize(0, 16);
  r.hand_imu = ImuStream{};
  r.labels = LabelStream{};
  r.labels->names = {"Re"};
  for (auto write : {0, 1}) {
    const auto path = dir / ("e" + std::to_string(write) + ".h5");
    if (write == 0) {
      write_recording(path, r);
    } else {
      RecordingWriter w(path, {});
      w.declare_emg(16, 2000.0);
      w.declare_imu("hand_imu", 400.0, GravityMode::included, true, true, false);
      w.write_labels(*r.labels);
      w.close();
    }
    const Recording back = read_recording(path);
    EXPECT_EQ(streams_in(back), (std::vector<std::string>{"emg", "hand_imu", "labels"}));
    EXPECT_EQ(back.emg->size(), 0u);
    EXPECT_EQ(back.emg->data.cols(), 16);
    EXPECT_EQ(back.hand_imu->size(), 0u);
    EXPECT_EQ(back.labels->names, std::vector<std::string>{"Re"});
  }
}

TEST(RecordingFile, RequireNamesTheMissingStreamAndWhatTheFileHas) {
  Recording r;
  r.emg = EmgStream{};
  r.hand_imu = ImuStream{};
  r.labels = LabelStream{};
  EXPECT_EQ(&require_emg(r, "session3.h5"), &*r.emg);
  EXPECT_EQ(&require_imu(r, "hand_imu", "session3.h5"), &*r.hand_imu);
  EXPECT_EQ(test::thrown_message(
                [&] { require_imu(r, "forearm_imu", "session3.h5"); }),
            "session3.h5: no stream 'forearm_imu' (the file has emg, hand_imu, "
            "labels)");
  EXPECT_EQ(test::thrown_message([&] { require_truth(Recording{}, "x.h5"); }),
            "x.h5: no stream 'truth' (the file has no streams)");
  EXPECT_THROW(require_force(r, "x.h5"), InputError);
  EXPECT_THROW(require_mocap(r, "x.h5"), InputError);
  EXPECT_THROW(require_imu(r, "imu_elbow", "x.h5"), ConfigError);
}

TEST(RecordingFile, WriteRecordingReplacesAFileAtomically) {
  test::TempDir dir("rec-replace");
  Recording r = sample();
  write_recording(dir / "s.h5", r);
  // A bad recording is refused before anything is written: the old file stays.
  Recording bad = r;
  bad.force->value[3] = std::nan("");
  EXPECT_EQ(test::thrown_message([&] { write_recording(dir / "s.h5", bad); }),
            (dir / "s.h5").string() + ": stream 'force': value[3] is nan");
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5.partial"));
  expect_same(r, read_recording(dir / "s.h5"));
  r.subject = "S04";
  write_recording(dir / "s.h5", r);
  EXPECT_EQ(read_recording(dir / "s.h5").subject, "S04");
  EXPECT_THROW(write_recording(dir / "no-such-dir" / "s.h5", r), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "no-such-dir"));
}

// --- The structure that h5py and MATLAB users see (docs/recording-format.md)

struct H5File {
  hid_t id;
  explicit H5File(const std::filesystem::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
};

struct Shape {
  H5T_class_t cls;
  std::size_t size;
  std::vector<hsize_t> dims;
};

Shape dataset_shape(hid_t file, const char* path) {
  Shape s{H5T_NO_CLASS, 0, {}};
  const hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return s;
  const hid_t t = H5Dget_type(d), sp = H5Dget_space(d);
  s.cls = H5Tget_class(t);
  s.size = H5Tget_size(t);
  s.dims.resize(std::size_t(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, s.dims.data(), nullptr);
  H5Sclose(sp);
  H5Tclose(t);
  H5Dclose(d);
  return s;
}

// A scalar string attribute of object `obj` (variable-length UTF-8).
std::string string_attr(hid_t file, const char* obj, const char* name) {
  const hid_t a = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << obj << " " << name;
  if (a < 0) return "";
  const hid_t t = H5Aget_type(a);
  EXPECT_EQ(H5Tget_class(t), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(t), 0);
  EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8);
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

double number_attr(hid_t file, const char* obj, const char* name, H5T_class_t cls, std::size_t size) {
  const hid_t a = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << obj << " " << name;
  if (a < 0) return NAN;
  const hid_t t = H5Aget_type(a);
  EXPECT_EQ(H5Tget_class(t), cls) << obj << " " << name;
  EXPECT_EQ(H5Tget_size(t), size) << obj << " " << name;
  double v = NAN;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Tclose(t);
  H5Aclose(a);
  return v;
}

void expect_layout(const std::filesystem::path& path) {
  H5File f(path);
  ASSERT_GE(f.id, 0);
  EXPECT_EQ(string_attr(f.id, "/", "format"), "midhmi-recording");
  EXPECT_EQ(number_attr(f.id, "/", "version", H5T_INTEGER, 4), 2.0);
  EXPECT_EQ(string_attr(f.id, "/", "subject"), "S03");
  EXPECT_EQ(string_attr(f.id, "/", "session"), "session3");
  EXPECT_EQ(string_attr(f.id, "/", "device"), "armband v2 (4x16)");
  EXPECT_EQ(string_attr(f.id, "/", "notes"), "gr\u00fc\u00dfe: UTF-8 survives");

  const auto expect = [&](const char* p, H5T_class_t cls, std::size_t size, std::vector<hsize_t> dims) {
    const Shape s = dataset_shape(f.id, p);
    EXPECT_EQ(s.cls, cls) << p;
    EXPECT_EQ(s.size, size) << p;
    EXPECT_EQ(s.dims, dims) << p;
  };
  expect("/emg/t", H5T_FLOAT, 8, {2500});
  expect("/emg/data", H5T_FLOAT, 4, {2500, 8});
  EXPECT_EQ(number_attr(f.id, "/emg", "rate_hz", H5T_FLOAT, 8), 2000.0);
  EXPECT_EQ(number_attr(f.id, "/emg", "pitch_mm", H5T_FLOAT, 8), 8.75);
  EXPECT_EQ(string_attr(f.id, "/emg", "layout"), "2x4");

  expect("/hand_imu/t", H5T_FLOAT, 8, {900});
  expect("/hand_imu/acc", H5T_FLOAT, 8, {900, 3});
  expect("/hand_imu/gyro", H5T_FLOAT, 8, {900, 3});
  expect("/hand_imu/quat", H5T_FLOAT, 8, {900, 4});
  EXPECT_EQ(string_attr(f.id, "/hand_imu/acc", "gravity"), "removed");
  EXPECT_EQ(number_attr(f.id, "/hand_imu", "rate_hz", H5T_FLOAT, 8), 400.0);
  expect("/forearm_imu/quat", H5T_FLOAT, 8, {120, 4});
  EXPECT_EQ(H5Lexists(f.id, "/forearm_imu/acc", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Lexists(f.id, "/forearm_imu/gyro", H5P_DEFAULT), 0);

  expect("/force/t", H5T_FLOAT, 8, {37});
  expect("/force/value", H5T_FLOAT, 8, {37});
  EXPECT_EQ(number_attr(f.id, "/force", "rate_hz", H5T_FLOAT, 8), 10.0);
  expect("/mocap/position", H5T_FLOAT, 8, {250, 3});
  expect("/mocap/quat", H5T_FLOAT, 8, {250, 4});
  expect("/mocap/t", H5T_FLOAT, 8, {250});

  expect("/labels/t_start", H5T_FLOAT, 8, {5});
  expect("/labels/t_end", H5T_FLOAT, 8, {5});
  expect("/labels/gesture", H5T_INTEGER, 4, {5});
  EXPECT_EQ(H5Aexists_by_name(f.id, "/labels", "rate_hz", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Lexists(f.id, "/labels/t", H5P_DEFAULT), 0);
  {
    // names: a 1-D attribute of variable-length strings.
    const hid_t a = H5Aopen_by_name(f.id, "/labels", "names", H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    EXPECT_GT(H5Tis_variable_str(t), 0);
    hsize_t n = 0;
    EXPECT_EQ(H5Sget_simple_extent_ndims(sp), 1);
    H5Sget_simple_extent_dims(sp, &n, nullptr);
    ASSERT_EQ(n, 8u);
    std::vector<char*> p(8);
    H5Aread(a, t, p.data());
    EXPECT_STREQ(p[0], "Re");
    EXPECT_STREQ(p[7], "LP");
    H5Dvlen_reclaim(t, sp, H5P_DEFAULT, p.data());
    H5Sclose(sp);
    H5Tclose(t);
    H5Aclose(a);
    int gesture[5] = {};
    const hid_t d = H5Dopen2(f.id, "/labels/gesture", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, gesture);
    H5Dclose(d);
    EXPECT_EQ(gesture[2], 7);
  }

  expect("/truth/t", H5T_FLOAT, 8, {50});
  expect("/truth/series/hand_stationary", H5T_FLOAT, 8, {50, 1});
  expect("/truth/series/world_p_hand", H5T_FLOAT, 8, {50, 3});
  expect("/truth/constants/q_offset", H5T_FLOAT, 8, {4});
  expect("/truth/constants/clock_offset_s", H5T_FLOAT, 8, {1});

  // Row-major [N, C]: element (i, c) of the file is sample i of channel c.
  float row[8];
  const hid_t d = H5Dopen2(f.id, "/emg/data", H5P_DEFAULT);
  const hid_t sp = H5Dget_space(d);
  const hsize_t start[2] = {1234, 0}, count[2] = {1, 8};
  H5Sselect_hyperslab(sp, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(2, count, nullptr);
  H5Dread(d, H5T_NATIVE_FLOAT, mem, sp, H5P_DEFAULT, row);
  H5Sclose(mem);
  H5Sclose(sp);
  H5Dclose(d);
  EXPECT_EQ(row[5], float(100.0 * std::sin(0.01 * 1234 + 5) + 5));
}

TEST(RecordingFile, LayoutSeenThroughTheHdf5CApi) {
  test::TempDir dir("rec-layout");
  write_recording(dir / "whole.h5", sample());
  expect_layout(dir / "whole.h5");
  stream_out(dir / "stream.h5", sample());
  expect_layout(dir / "stream.h5");
}

TEST(RecordingFile, StreamedDatasetsAreChunkedByAboutOneSecond) {
  test::TempDir dir("rec-chunks");
  stream_out(dir / "s.h5", sample());
  H5File f(dir / "s.h5");
  const auto chunk_rows = [&](const char* path) {
    const hid_t d = H5Dopen2(f.id, path, H5P_DEFAULT);
    const hid_t p = H5Dget_create_plist(d);
    hsize_t c[2] = {0, 0};
    EXPECT_EQ(H5Pget_layout(p), H5D_CHUNKED) << path;
    H5Pget_chunk(p, 2, c);
    hsize_t max[2] = {0, 0};
    const hid_t sp = H5Dget_space(d);
    H5Sget_simple_extent_dims(sp, nullptr, max);
    EXPECT_EQ(max[0], H5S_UNLIMITED) << path;
    H5Sclose(sp);
    H5Pclose(p);
    H5Dclose(d);
    return c[0];
  };
  EXPECT_EQ(chunk_rows("/emg/data"), 2000u);
  EXPECT_EQ(chunk_rows("/emg/t"), 2000u);
  EXPECT_EQ(chunk_rows("/hand_imu/acc"), 400u);
  EXPECT_EQ(chunk_rows("/force/value"), 10u);
}

// --- The writer's argument checks

TEST(RecordingWriter, RefusesMisuseWithConfigError) {
  test::TempDir dir("rec-misuse");
  const std::string src = (dir / "w.h5").string();
  RecordingWriter w(dir / "w.h5", {});
  EXPECT_EQ(w.path(), dir / "w.h5");
  w.declare_emg(4, 1000.0, "2x2", 5.0);
  w.declare_imu("hand_imu", 400.0, GravityMode::included, true, false, false);
  EXPECT_EQ(
      test::thrown_message<ConfigError>([&] { w.declare_emg(4, 1000.0); }),
      src + ": declare_emg: stream 'emg' was already declared");
  EXPECT_EQ(test::thrown_message<ConfigError>([&] {
              w.declare_imu("imu_head", 100.0, GravityMode::included, true,
                            true, true);
            }),
            src + ": declare_imu: unknown IMU stream 'imu_head' (expected "
                  "'hand_imu' or 'forearm_imu')");
  EXPECT_EQ(test::thrown_message<ConfigError>([&] {
              w.append_force(std::vector<double>{1.0},
                             std::vector<double>{1.0});
            }),
            src + ": append_force: stream 'force' was not declared");
  Rows<float> data(3, 4);
  data.setZero();
  EXPECT_EQ(test::thrown_message<ConfigError>([&] {
              w.append_emg(std::vector<double>{1.0, 2.0}, data);
            }),
            src + ": append_emg: 2 timestamps but 3 rows of 'data'");
  Rows<float> wide(2, 5);
  wide.setZero();
  EXPECT_EQ(test::thrown_message<ConfigError>([&] {
              w.append_emg(std::vector<double>{1.0, 2.0}, wide);
            }),
            src + ": append_emg: 'data' has 5 columns, expected 4");
  Rows<double> acc(1, 3), gyro(1, 3);
  acc.setZero();
  gyro.setZero();
  EXPECT_EQ(test::thrown_message<ConfigError>([&] {
              w.append_imu("hand_imu", std::vector<double>{1.0}, acc, gyro,
                           Rows<double>());
            }),
            src +
                ": append_imu: stream 'hand_imu' was declared without 'gyro'");

  // Samples that a reader would reject are refused as InputError, and nothing of the block is kept.
  Rows<float> ok(2, 4);
  ok << 1, 2, 3, 4, 5, 6, 7, 8;
  w.append_emg(std::vector<double>{0.5, 0.75}, ok);
  EXPECT_EQ(test::thrown_message([&] {
              w.append_emg(std::vector<double>{1.0, 0.75}, ok);
            }),
            src + ": stream 'emg': t[3] = 0.75 does not increase (t[2] = 1)");
  Rows<float> nan = ok;
  nan(1, 2) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(test::thrown_message([&] {
              w.append_emg(std::vector<double>{1.0, 2.0}, nan);
            }),
            src + ": stream 'emg': data[3, 2] is inf");
  w.flush();  // the file is now in SWMR mode
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { w.declare_force(10.0); }),
            src + ": declare_force: declare every stream before the first "
                  "write or flush (HDF5's SWMR mode "
                  "adds nothing to a file being streamed)");
  w.close();
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { w.flush(); }),
            src + ": flush: the writer is closed");
  const Recording back = read_recording(dir / "w.h5");
  EXPECT_EQ(back.emg->t, (std::vector<double>{0.5, 0.75}));
  EXPECT_TRUE(back.emg->data == ok);
  EXPECT_EQ(back.emg->layout, "2x2");
}

TEST(RecordingWriter, LabelsAreCheckedAsTheReaderChecksThem) {
  test::TempDir dir("rec-labels");
  const std::string src = (dir / "w.h5").string();
  RecordingWriter w(dir / "w.h5", {});
  w.declare_labels({"Re", "CG"});
  const std::vector<double> a{1.0}, b{2.0};
  EXPECT_EQ(
      test::thrown_message([&] { w.append_labels(a, b, std::vector<int>{2}); }),
      src + ": stream 'labels': gesture[0] = 2 is out of range of 'names' (2 "
            "names)");
  EXPECT_EQ(
      test::thrown_message([&] { w.append_labels(b, a, std::vector<int>{1}); }),
      src + ": stream 'labels': t_start[0] = 2 > t_end[0] = 1");
  w.append_labels(a, b, std::vector<int>{1});
  LabelStream other;
  other.names = {"X"};
  EXPECT_EQ(test::thrown_message<ConfigError>([&] { w.write_labels(other); }),
            src + ": write_labels: the labels were declared with other names");
  w.close();
  const Recording back = read_recording(dir / "w.h5");
  EXPECT_EQ(back.labels->gesture, std::vector<int>{1});
  EXPECT_EQ(back.labels->names, (std::vector<std::string>{"Re", "CG"}));
}

TEST(RecordingWriter, DestructorClosesAndMoveKeepsTheFile) {
  test::TempDir dir("rec-dtor");
  {
    RecordingWriter a(dir / "d.h5", {"S9", "", "", ""});
    a.declare_force(10.0);
    RecordingWriter b = std::move(a);
    b.append_force(std::vector<double>{1.0, 2.0}, std::vector<double>{3.0, 4.0});
  }
  const Recording back = read_recording(dir / "d.h5");
  EXPECT_EQ(back.subject, "S9");
  EXPECT_EQ(back.force->value, (std::vector<double>{3.0, 4.0}));
}

}  // namespace
}  // namespace midhmi::io
