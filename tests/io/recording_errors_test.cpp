// One test per rule the reader checks: each takes a valid file, breaks one
// thing with the HDF5 C API (as another tool might), and checks that the
// message names the file, the stream, the dataset, the row and the column.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

Recording base() {
  Recording r;
  r.subject = "S1";
  EmgStream emg;
  emg.data.resize(20, 4);
  for (int i = 0; i < 20; ++i) {
    emg.t.push_back(i / 2000.0);
    for (int c = 0; c < 4; ++c) emg.data(i, c) = float(i + c);
  }
  r.emg = emg;
  ImuStream imu;
  imu.acc.setConstant(200, 3, 0.5);
  imu.gyro.setConstant(200, 3, 0.25);
  imu.quat.setZero(200, 4);
  imu.quat.col(0).setOnes();
  for (int i = 0; i < 200; ++i) imu.t.push_back(i / 400.0);
  r.hand_imu = imu;
  ForceStream force;
  for (int i = 0; i < 10; ++i) {
    force.t.push_back(i / 10.0);
    force.value.push_back(i);
  }
  r.force = force;
  MocapStream mocap;
  mocap.position.setConstant(10, 3, 1.0);
  mocap.quat.setZero(10, 4);
  mocap.quat.col(0).setOnes();
  for (int i = 0; i < 10; ++i) mocap.t.push_back(i / 100.0);
  r.mocap = mocap;
  LabelStream labels;
  labels.names = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};
  labels.t_start = {0.0, 0.5, 13.0};
  labels.t_end = {0.5, 1.0, 14.0};
  labels.gesture = {0, 1, 2};
  r.labels = labels;
  TruthStream truth;
  truth.t = {0.0, 0.1, 0.2, 0.3, 0.4};
  truth.series["world_p_hand"] = Rows<double>::Zero(5, 3);
  truth.constants["q_offset"] = {1.0, 0.0, 0.0, 0.0};
  r.truth = truth;
  return r;
}

class RecordingErrors : public ::testing::Test {
 protected:
  test::TempDir dir{"rec-errors"};
  std::filesystem::path path = dir / "s.h5";
  std::string src = path.string();

  void SetUp() override { write_recording(path, base()); }

  // Opens the file for writing, lets `edit` break it, closes it.
  void edit(const std::function<void(hid_t)>& f) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    f(file);
    ASSERT_GE(H5Fclose(file), 0);
  }

  // The reader's error once `f` has broken a freshly written valid file.
  std::string error_after(const std::function<void(hid_t)>& f) {
    SetUp();
    edit(f);
    return error();
  }

  std::string error() {
    return test::thrown_message([&] { read_recording(path); }, "no error");
  }
};

// Replaces the dataset at `name` by one of `type` and `dims` holding `values` (doubles, converted).
void replace(hid_t file, const char* name, hid_t type, std::vector<hsize_t> dims, const std::vector<double>& values) {
  if (H5Lexists(file, name, H5P_DEFAULT) > 0) H5Ldelete(file, name, H5P_DEFAULT);
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t d = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(d, 0) << name;
  if (!values.empty()) H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(d);
}

// Overwrites one element of a dataset (row-major index) with `v`.
void poke(hid_t file, const char* name, std::vector<hsize_t> at, double v) {
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  std::vector<hsize_t> one(at.size(), 1);
  H5Sselect_hyperslab(space, H5S_SELECT_SET, at.data(), nullptr, one.data(), nullptr);
  const hid_t mem = H5Screate_simple(1, one.data(), nullptr);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &v);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
}

void set_attr(hid_t file, const char* obj, const char* name, hid_t type, const void* value) {
  if (H5Aexists_by_name(file, obj, name, H5P_DEFAULT) > 0) H5Adelete_by_name(file, obj, name, H5P_DEFAULT);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate_by_name(file, obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value);
  H5Aclose(a);
  H5Sclose(space);
}

// A fixed-length string attribute, as h5py writes np.bytes_ values.
void set_string_attr(hid_t file, const char* obj, const char* name, const std::string& value) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, value.size() + 1);
  set_attr(file, obj, name, t, value.c_str());
  H5Tclose(t);
}

std::vector<double> ramp(std::size_t n, double step) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(double(i) * step);
  return v;
}

TEST_F(RecordingErrors, ValidFileReads) {
  std::vector<std::string> warnings;
  const Recording r = read_recording(path, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(r.hand_imu->size(), 200u);
  EXPECT_EQ(r.labels->gesture, (std::vector<int>{0, 1, 2}));
}

// Version 1 named the IMU groups imu_hand and imu_forearm: such a file
// reads as the same streams, its messages naming the groups as it has them,
// and a version-1 file with the new names has no IMU (they are not its streams).
TEST_F(RecordingErrors, AVersion1FileReadsItsImuGroupsByTheirOldNames) {
  const Recording now = read_recording(path);
  const int one = 1;
  edit([&](hid_t f) {
    set_attr(f, "/", "version", H5T_NATIVE_INT, &one);
    H5Lmove(f, "hand_imu", f, "imu_hand", H5P_DEFAULT, H5P_DEFAULT);
  });
  std::vector<std::string> warnings;
  const Recording old = read_recording(path, &warnings);
  EXPECT_TRUE(warnings.empty());
  ASSERT_TRUE(old.hand_imu.has_value());
  EXPECT_EQ(old.hand_imu->t, now.hand_imu->t);
  EXPECT_EQ(old.hand_imu->quat, now.hand_imu->quat);

  edit([](hid_t f) { H5Ldelete(f, "imu_hand/t", H5P_DEFAULT); });
  EXPECT_EQ(error(), src + ": stream 'imu_hand': missing dataset 't'");

  edit([&](hid_t f) {
    H5Ldelete(f, "imu_hand", H5P_DEFAULT);
    H5Lmove(f, "emg", f, "hand_imu", H5P_DEFAULT, H5P_DEFAULT);  // any group of that name
  });
  warnings.clear();
  try {
    (void)read_recording(path, &warnings);
  } catch (const Error&) {  // no sEMG left: may be refused, after the warning
  }
  EXPECT_EQ(warnings, (std::vector<std::string>{src + ": ignored '/hand_imu' (not a stream of format version 1)"}));
}

TEST_F(RecordingErrors, FormatAndVersion) {
  edit([](hid_t f) { H5Adelete(f, "format"); });
  EXPECT_EQ(error(), src + ": missing root attribute 'format' (not a midhmi recording)");
  edit([](hid_t f) { set_string_attr(f, "/", "format", "other-thing"); });
  EXPECT_EQ(error(), src + ": root attribute 'format' is 'other-thing', expected 'midhmi-recording'");
  // A fixed-length string is read as well as a variable-length one.
  edit([](hid_t f) { set_string_attr(f, "/", "format", "midhmi-recording"); });
  EXPECT_EQ(error(), "no error");

  const int three = 3, zero = 0;
  edit([&](hid_t f) { set_attr(f, "/", "version", H5T_NATIVE_INT, &three); });
  EXPECT_EQ(error(), src + ": version 3 is not supported (this reader knows versions 1 to 2)");
  edit([&](hid_t f) { set_attr(f, "/", "version", H5T_NATIVE_INT, &zero); });
  EXPECT_EQ(error(), src + ": version 0 is not supported (this reader knows versions 1 to 2)");
  const double one = 1.0;
  edit([&](hid_t f) { set_attr(f, "/", "version", H5T_NATIVE_DOUBLE, &one); });
  EXPECT_EQ(error(), src + ": root attribute 'version' has dtype float64, expected an integer");
  edit([](hid_t f) { H5Adelete(f, "version"); });
  EXPECT_EQ(error(), src + ": missing root attribute 'version'");
}

TEST_F(RecordingErrors, StreamWithoutTimestampsOrRate) {
  EXPECT_EQ(error_after([](hid_t f) { H5Ldelete(f, "/hand_imu/t", H5P_DEFAULT); }),
            src + ": stream 'hand_imu': missing dataset 't'");
  SetUp();
  edit([](hid_t f) { H5Adelete_by_name(f, "/emg", "rate_hz", H5P_DEFAULT); });
  EXPECT_EQ(error(), src + ": stream 'emg': missing attribute 'rate_hz'");
  edit([](hid_t f) { set_string_attr(f, "/emg", "rate_hz", "2 kHz"); });
  EXPECT_EQ(error(), src + ": stream 'emg': attribute 'rate_hz' has dtype string, expected a number");
  const double zero = 0.0;
  edit([&](hid_t f) { set_attr(f, "/emg", "rate_hz", H5T_NATIVE_DOUBLE, &zero); });
  EXPECT_EQ(error(), src + ": stream 'emg': rate_hz = 0 is not a positive number");
  // An integer rate, as h5py writes `attrs['rate_hz'] = 2000`, is a number.
  const long long rate = 2000;
  edit([&](hid_t f) { set_attr(f, "/emg", "rate_hz", H5T_NATIVE_LLONG, &rate); });
  EXPECT_EQ(error(), "no error");
  EXPECT_EQ(read_recording(path).emg->rate_hz, 2000.0);
}

TEST_F(RecordingErrors, NotAGroupOrNotADataset) {
  EXPECT_EQ(error_after([](hid_t f) {
              H5Ldelete(f, "/force", H5P_DEFAULT);
              replace(f, "/force", H5T_IEEE_F64LE, {3}, {1, 2, 3});
            }),
            src + ": '/force' is not a group");
  EXPECT_EQ(error_after([](hid_t f) {
              H5Ldelete(f, "/mocap/t", H5P_DEFAULT);
              H5Gclose(H5Gcreate2(f, "/mocap/t", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
            }),
            src + ": stream 'mocap': 't' is not a dataset");
}

TEST_F(RecordingErrors, WrongDtypes) {
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/emg/data", H5T_IEEE_F64LE, {20, 4}, std::vector<double>(80, 1.0)); }),
            src + ": stream 'emg': dataset 'data' has dtype float64, expected float32");
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/force/t", H5T_STD_I64LE, {10}, ramp(10, 1.0)); }),
            src + ": stream 'force': dataset 't' has dtype int64, expected float64");
  SetUp();
  edit([](hid_t f) { replace(f, "/labels/gesture", H5T_IEEE_F32LE, {3}, {0, 1, 2}); });
  EXPECT_EQ(error(), src + ": stream 'labels': dataset 'gesture' has dtype float32, expected an integer type");
  // Any integer type holds gesture indices (h5py's default is int64).
  edit([](hid_t f) { replace(f, "/labels/gesture", H5T_STD_U8LE, {3}, {2, 1, 0}); });
  EXPECT_EQ(read_recording(path).labels->gesture, (std::vector<int>{2, 1, 0}));
}

TEST_F(RecordingErrors, WrongShapes) {
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/emg/data", H5T_IEEE_F32LE, {20}, std::vector<double>(20, 1.0)); }),
            src + ": stream 'emg': dataset 'data' has shape [20], expected [N, C]");
  EXPECT_EQ(error_after([](hid_t f) {
              replace(f, "/hand_imu/acc", H5T_IEEE_F64LE, {200, 4}, std::vector<double>(800, 0.0));
            }),
            src + ": stream 'hand_imu': dataset 'acc' has shape [200, 4], expected [N, 3]");
  EXPECT_EQ(error_after([](hid_t f) {
              replace(f, "/hand_imu/quat", H5T_IEEE_F64LE, {200, 3}, std::vector<double>(600, 0.0));
            }),
            src + ": stream 'hand_imu': dataset 'quat' has shape [200, 3], expected [N, 4]");
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/force/t", H5T_IEEE_F64LE, {10, 1}, ramp(10, 0.1)); }),
            src + ": stream 'force': dataset 't' has shape [10, 1], expected [N]");
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/truth/series/x", H5T_IEEE_F64LE, {5}, ramp(5, 1.0)); }),
            src + ": stream 'truth': dataset 'series/x' has shape [5], expected [N, C]");
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/truth/constants/g", H5T_IEEE_F64LE, {1, 1}, {9.8}); }),
            src + ": stream 'truth': dataset 'constants/g' has shape [1, 1], expected [N]");
}

TEST_F(RecordingErrors, LengthMismatchBetweenTimestampsAndData) {
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/force/value", H5T_IEEE_F64LE, {9}, ramp(9, 1.0)); }),
            src + ": stream 'force': 'value' has 9 rows but 't' has 10");
  EXPECT_EQ(error_after([](hid_t f) {
              replace(f, "/hand_imu/gyro", H5T_IEEE_F64LE, {201, 3}, std::vector<double>(603, 0.0));
            }),
            src + ": stream 'hand_imu': 'gyro' has 201 rows but 't' has 200");
  EXPECT_EQ(error_after([](hid_t f) {
              replace(f, "/truth/series/world_p_hand", H5T_IEEE_F64LE, {4, 3}, std::vector<double>(12, 0.0));
            }),
            src + ": stream 'truth': 'series/world_p_hand' has 4 rows but 't' has 5");
  EXPECT_EQ(error_after([](hid_t f) { replace(f, "/labels/t_end", H5T_IEEE_F64LE, {2}, {0.5, 1.0}); }),
            src + ": stream 'labels': 't_end' has 2 rows but 't_start' has 3");
}

TEST_F(RecordingErrors, TimestampsThatDoNotIncrease) {
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/hand_imu/t", {120}, 119 / 400.0); }),
            src + ": stream 'hand_imu': t[120] = 0.2975 does not increase (t[119] = 0.2975)");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/truth/t", {3}, 0.05); }),
            src + ": stream 'truth': t[3] = 0.05 does not increase (t[2] = 0.2)");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/emg/t", {7}, std::numeric_limits<double>::infinity()); }),
            src + ": stream 'emg': t[7] is inf");
}

TEST_F(RecordingErrors, SamplesThatAreNotFinite) {
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/emg/data", {12, 3}, std::nan("")); }),
            src + ": stream 'emg': data[12, 3] is nan");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/mocap/position", {5, 1}, -std::numeric_limits<double>::infinity()); }),
            src + ": stream 'mocap': position[5, 1] is -inf");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/force/value", {4}, std::nan("")); }),
            src + ": stream 'force': value[4] is nan");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/truth/constants/q_offset", {2}, std::nan("")); }),
            src + ": stream 'truth': constants/q_offset[2] is nan");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/labels/t_end", {1}, std::nan("")); }),
            src + ": stream 'labels': t_end[1] is nan");
}

TEST_F(RecordingErrors, Labels) {
  edit([](hid_t f) { replace(f, "/labels/gesture", H5T_STD_I32LE, {3}, {0, 8, 2}); });
  EXPECT_EQ(error(), src + ": stream 'labels': gesture[1] = 8 is out of range of 'names' (8 names)");
  edit([](hid_t f) { replace(f, "/labels/gesture", H5T_STD_I64LE, {3}, {0, 1, -1}); });
  EXPECT_EQ(error(), src + ": stream 'labels': gesture[2] = -1 is out of range of 'names' (8 names)");
  edit([](hid_t f) { replace(f, "/labels/gesture", H5T_STD_I64LE, {3}, {0, 1, 1e12}); });
  EXPECT_EQ(error(), src + ": stream 'labels': gesture[2] = 1000000000000 is out of range of 'names' (8 names)");
  EXPECT_EQ(error_after([](hid_t f) { poke(f, "/labels/t_start", {2}, 14.5); }),
            src + ": stream 'labels': t_start[2] = 14.5 > t_end[2] = 14");
  SetUp();
  edit([](hid_t f) { H5Adelete_by_name(f, "/labels", "names", H5P_DEFAULT); });
  EXPECT_EQ(error(), src + ": stream 'labels': missing attribute 'names'");
  const int not_names = 3;
  edit([&](hid_t f) { set_attr(f, "/labels", "names", H5T_NATIVE_INT, &not_names); });
  EXPECT_EQ(error(), src + ": stream 'labels': attribute 'names' has dtype int32, expected strings");
  edit([&](hid_t f) { set_string_attr(f, "/labels", "names", "Re"); });
  EXPECT_EQ(error(), src + ": stream 'labels': attribute 'names' has shape [], expected [M]");
}

TEST_F(RecordingErrors, GravityIsNeverGuessed) {
  edit([](hid_t f) { H5Adelete_by_name(f, "/hand_imu/acc", "gravity", H5P_DEFAULT); });
  EXPECT_EQ(error(), src + ": stream 'hand_imu': dataset 'acc': missing attribute 'gravity' ('included' or 'removed')");
  edit([](hid_t f) { set_string_attr(f, "/hand_imu/acc", "gravity", "sometimes"); });
  EXPECT_EQ(error(),
            src +
                ": stream 'hand_imu': dataset 'acc': attribute 'gravity' is 'sometimes', expected 'included' or "
                "'removed'");
}

TEST_F(RecordingErrors, EmgAttributes) {
  edit([](hid_t f) { set_string_attr(f, "/emg", "layout", "4 by 16"); });
  EXPECT_EQ(error(), src + ": stream 'emg': layout '4 by 16' is not 'rows x columns' such as '4x16'");
  const double pitch = -2.0;
  edit([&](hid_t f) {
    set_string_attr(f, "/emg", "layout", "2x2");
    set_attr(f, "/emg", "pitch_mm", H5T_NATIVE_DOUBLE, &pitch);
  });
  EXPECT_EQ(error(), src + ": stream 'emg': pitch_mm = -2 is not a number >= 0");
  // layout and pitch_mm may be absent: unknown.
  edit([](hid_t f) {
    H5Adelete_by_name(f, "/emg", "layout", H5P_DEFAULT);
    H5Adelete_by_name(f, "/emg", "pitch_mm", H5P_DEFAULT);
  });
  const Recording r = read_recording(path);
  EXPECT_EQ(r.emg->layout, "");
  EXPECT_EQ(r.emg->pitch_mm, 0.0);
}

TEST_F(RecordingErrors, UnknownObjectsAreReportedNotFatal) {
  edit([](hid_t f) { H5Gclose(H5Gcreate2(f, "/eye_tracker", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)); });
  std::vector<std::string> warnings;
  const Recording r = read_recording(path, &warnings);
  EXPECT_EQ(warnings, std::vector<std::string>{src + ": ignored '/eye_tracker' (not a stream of format version 2)"});
  EXPECT_EQ(r.force->size(), 10u);
}

// In a closed file, rows that were never written (fill values) are data errors.
TEST_F(RecordingErrors, UnwrittenRowsOfAClosedFile) {
  RecordingWriter w(path, {});
  w.declare_force(10.0);
  w.append_force(std::vector<double>{0.0, 0.1}, std::vector<double>{1.0, 2.0});
  w.close();
  edit([](hid_t f) {
    for (const char* name : {"/force/t", "/force/value"}) {
      const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
      const hsize_t n = 4;
      H5Dset_extent(d, &n);
      H5Dclose(d);
    }
  });
  EXPECT_EQ(error(), src + ": stream 'force': t[2] is nan");
}

// A file left open by its writer (here: extended by hand in an SWMR writer
// that is then killed) is read up to the rows that all datasets hold.
TEST_F(RecordingErrors, CutOffFilesAreTrimmedWithWarnings) {
  {
    RecordingWriter w(path, {});
    w.declare_emg(4, 2000.0);
    w.declare_force(10.0);
    Rows<float> data(20, 4);
    data.setOnes();
    w.append_emg(ramp(20, 1e-3), data);
    w.append_force(ramp(10, 0.1), ramp(10, 1.0));
    w.close();
  }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR | H5F_ACC_SWMR_WRITE, fapl);
    if (f < 0) _exit(3);
    // emg: five more timestamps than samples. force: three rows that
    // nothing was written to (their fill value).
    const hid_t t = H5Dopen2(f, "/emg/t", H5P_DEFAULT);
    const hsize_t n = 25;
    H5Dset_extent(t, &n);
    const std::vector<double> more = {0.02, 0.021, 0.022, 0.023, 0.024};
    const hid_t space = H5Dget_space(t);
    const hsize_t start = 20, count = 5;
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    const hid_t mem = H5Screate_simple(1, &count, nullptr);
    H5Dwrite(t, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, more.data());
    for (const char* name : {"/force/t", "/force/value"}) {
      const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
      const hsize_t m = 13;
      H5Dset_extent(d, &m);
    }
    H5Fflush(f, H5F_SCOPE_GLOBAL);
    raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  std::vector<std::string> warnings;
  const Recording r = read_recording(path, &warnings);
  EXPECT_EQ(r.emg->size(), 20u);
  EXPECT_EQ(r.emg->data.rows(), 20);
  EXPECT_EQ(r.force->size(), 10u);
  EXPECT_EQ(r.force->value, ramp(10, 1.0));
  EXPECT_EQ(warnings, (std::vector<std::string>{
                          src + ": the file was not closed by its writer (cut off, or still being written): each "
                                "stream is read up to its last complete row",
                          src + ": stream 'emg': datasets end at different rows (data: 20, t: 25); kept the first 20",
                          src + ": stream 'force': rows 10..12 were never written (fill values); kept the first 10",
                      }));
}

}  // namespace
}  // namespace midhmi::io

namespace midhmi::io {
namespace {

// The bytes of a file, and the offset of its first global heap collection
// (where the variable-length strings live).
std::vector<char> file_bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::size_t first_collection(const std::vector<char>& bytes) {
  const std::string sig("GCOL\x01\x00\x00\x00", 8);
  const auto it = std::search(bytes.begin(), bytes.end(), sig.begin(), sig.end());
  return it == bytes.end() ? std::string::npos : std::size_t(it - bytes.begin());
}

TEST_F(RecordingErrors, RowsTheFileDoesNotStoreAreRefusedBeforeAnyAllocation) {
  RecordingWriter w(path, {});
  w.declare_force(10.0);
  w.append_force(std::vector<double>{0.0, 0.1}, std::vector<double>{1.0, 2.0});
  w.close();
  edit([](hid_t f) {
    for (const char* name : {"/force/t", "/force/value"}) {
      const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
      const hsize_t n = hsize_t(1) << 40;  // 8 TiB of doubles
      H5Dset_extent(d, &n);
      H5Dclose(d);
    }
  });
  const std::string e = error();
  EXPECT_EQ(e.rfind(src + ": dataset '/force/value' declares 1099511627776 rows, but the file stores at most ", 0), 0u) << e;
  EXPECT_NE(e.find(": the file is damaged"), std::string::npos) << e;
}

// A chunk's entry in the chunk index gives its stored size. An unfiltered
// chunk always stores the chunk's whole shape, so a smaller one is damage
// (or a raw write that bypassed HDF5's layout): its declared rows are not
// in the file, and nothing is allocated for them.
TEST_F(RecordingErrors, AChunkSmallerThanItsShapeIsRefusedBeforeAnyAllocation) {
  edit([](hid_t f) {
    for (const char* name : {"/force/t", "/force/value"}) {
      H5Ldelete(f, name, H5P_DEFAULT);
      const hsize_t rows = hsize_t(1) << 27;  // one chunk of 1 GiB of doubles
      const hid_t space = H5Screate_simple(1, &rows, nullptr);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(dcpl, 1, &rows);
      const hid_t d = H5Dcreate2(f, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      ASSERT_GE(d, 0) << name;
      const std::vector<double> ten = ramp(10, 0.1);
      const hsize_t origin = 0;
      // Direct chunk writes store the bytes as given: 80 of them.
      ASSERT_GE(H5Dwrite_chunk(d, H5P_DEFAULT, 0, &origin, ten.size() * sizeof(double), ten.data()), 0);
      H5Dclose(d);
      H5Pclose(dcpl);
      H5Sclose(space);
    }
  });
  const std::string e = error();
  EXPECT_EQ(e, src + ": dataset '/force/value': the chunk at rows 0..134217727 stores 80 bytes, but an unfiltered "
                     "chunk of its shape stores 1073741824: the file is damaged")
      << e;
}

// A virtual dataset's shape says nothing of what is stored: it is refused
// before its 2^40 rows are allocated for.
TEST_F(RecordingErrors, VirtualDatasetsAreRefused) {
  edit([](hid_t f) {
    H5Ldelete(f, "/force/value", H5P_DEFAULT);
    const hsize_t ten = 10, huge = hsize_t(1) << 40;
    const hid_t source = H5Screate_simple(1, &ten, nullptr);
    const hid_t space = H5Screate_simple(1, &huge, nullptr);
    const hsize_t start = 0;
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &ten, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    ASSERT_GE(H5Pset_virtual(dcpl, space, ".", "/force/t", source), 0);
    const hid_t d = H5Dcreate2(f, "/force/value", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Sclose(source);
  });
  EXPECT_EQ(error(), src + ": dataset '/force/value' has a virtual layout (its data would be in other datasets); a "
                           "recording's datasets are chunked or contiguous");
}

TEST_F(RecordingErrors, DamagedGlobalHeapIsRefusedAtItsByteOffset) {
  auto bytes = file_bytes(path);
  const std::size_t at = first_collection(bytes);
  ASSERT_NE(at, std::string::npos) << "the writer stores its strings in a global heap";
  // The first object's size (8 bytes after its 8-byte header, which follows
  // the collection's 16-byte header): far more than the collection holds.
  const std::size_t size_field = at + 16 + 8;
  ASSERT_EQ(bytes[size_field + 7], 0);
  bytes[size_field + 5] = 0x40;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
  }
  EXPECT_EQ(error().rfind(src + ": the file is damaged: the global heap collection at byte offset " + std::to_string(at) +
                              ": object 1 claims ",
                          0),
            0u)
      << error();
}

TEST_F(RecordingErrors, CollectionLargerThanTheFileIsRefused) {
  auto bytes = file_bytes(path);
  const std::size_t at = first_collection(bytes);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 8 + 6] = 0x01;  // the collection's size: 2^48 bytes more
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
  }
  EXPECT_NE(error().find("global heap collection at byte offset " + std::to_string(at) + ": its size"), std::string::npos)
      << error();
}

}  // namespace
}  // namespace midhmi::io
