// Importers: the Myo Armband Dataset's layout (the shared real data and
// hand-made broken sessions) and generic CSV files.
#include <gtest/gtest.h>

#include <fstream>

#include "midhmi/core/error.hpp"
#include "midhmi/io/csv_import.hpp"
#include "midhmi/io/myo_dataset.hpp"
#include "thrown_message.hpp"
#include "midhmi_test.hpp"

namespace midhmi::io {
namespace {

void write_dat(const std::filesystem::path& p, const std::vector<std::int16_t>& v) {
  std::ofstream f(p, std::ios::binary);
  for (auto x : v) {
    const auto u = std::uint16_t(x);
    f.put(char(u & 0xff)).put(char(u >> 8));
  }
}

TEST(MyoDataset, ReadsARealSessionAsOneLabelledRecording) {
  MIDHMI_REQUIRE_SHARED_DATA("myo-armband-evaluation");
  const auto dir = test::shared_data_dir() / "myo-armband-evaluation" / "Male0" / "training0";
  const Recording r = read_myo_session(dir, "Male0", "training0");
  ASSERT_TRUE(r.emg && r.labels);
  EXPECT_EQ(r.emg->channels(), 8);
  EXPECT_EQ(r.emg->rate_hz, 200.0);
  std::size_t samples = 0;
  for (int i = 0; i < 28; ++i) samples += std::filesystem::file_size(dir / ("classe_" + std::to_string(i) + ".dat")) / 16;
  EXPECT_EQ(r.emg->size(), samples);
  ASSERT_EQ(r.labels->size(), 28u);
  for (int i = 0; i < 28; ++i) EXPECT_EQ(r.labels->gesture[std::size_t(i)], i % 7);
  EXPECT_EQ(r.labels->names[5], "Hand Close");
  // The first sample is the first 16 bytes of classe_0.dat.
  std::ifstream f(dir / "classe_0.dat", std::ios::binary);
  for (int c = 0; c < 8; ++c) {
    std::int16_t v;
    f.read(reinterpret_cast<char*>(&v), 2);
    EXPECT_EQ(r.emg->data(0, c), float(v));
  }
  // Repetitions are joined with a one-second gap, and times increase.
  const double first_end = r.labels->t_end[0];
  EXPECT_NEAR(r.labels->t_start[1], first_end - 1 / 200.0 + kMyoRepetitionGap, 1e-9);
  for (std::size_t k = 1; k < r.emg->size(); ++k) ASSERT_GT(r.emg->t[k], r.emg->t[k - 1]);
  EXPECT_LE(r.emg->data.maxCoeff(), 127.0f);
  EXPECT_EQ(find_myo_sessions(test::shared_data_dir() / "myo-armband-evaluation").size(), 18u * 3u);
}

TEST(MyoDataset, BrokenFilesAreNamedWithTheByteOffset) {
  test::TempDir dir("myo");
  for (int i = 0; i < 28; ++i) write_dat(dir / ("classe_" + std::to_string(i) + ".dat"), std::vector<std::int16_t>(16, 3));
  EXPECT_EQ(read_myo_session(dir.path(), "X", "Y").emg->size(), 28u * 2u);
  write_dat(dir / "classe_5.dat", {1, 2, 3, 4, 5, 6, 7, 8, 300, 0, 0, 0, 0, 0, 0, 0});
  const std::string out_of_range = test::thrown_message([&] { read_myo_session(dir.path(), "X", "Y"); });
  EXPECT_NE(out_of_range.find("classe_5.dat: byte offset 16: value 300 is outside the MYO's -128..127"), std::string::npos)
      << out_of_range;
  write_dat(dir / "classe_5.dat", {1, 2, 3});
  const std::string torn = test::thrown_message([&] { read_myo_session(dir.path(), "X", "Y"); });
  EXPECT_NE(torn.find("classe_5.dat: 6 bytes is not a whole number"), std::string::npos) << torn;
  std::filesystem::remove(dir / "classe_5.dat");
  EXPECT_THROW(read_myo_session(dir.path(), "X", "Y"), InputError);
}

TEST(CsvImport, FilesWithOneLabelEach) {
  test::TempDir dir("csvimport");
  test::write_file(dir / "a.csv", "emg_0,emg_1,other\n1,2,9\n3,4,9\n");
  test::write_file(dir / "b.csv", "emg_0,emg_1,other\n5,6,9\n");
  CsvImportOptions o;
  o.rate_hz = 100;
  o.file_labels = {"CG", "SG"};
  const Recording r = import_csv({dir / "a.csv", dir / "b.csv"}, o);
  ASSERT_EQ(r.emg->size(), 3u);
  EXPECT_EQ(r.emg->channels(), 2);
  EXPECT_EQ(r.emg->data(2, 1), 6.0f);
  EXPECT_DOUBLE_EQ(r.emg->t[1], 0.01);
  EXPECT_DOUBLE_EQ(r.emg->t[2], 0.02 + kFileGap);  // after a gap
  EXPECT_EQ(r.labels->names, (std::vector<std::string>{"CG", "SG"}));
  EXPECT_EQ(r.labels->gesture, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(r.labels->t_end[0], 0.02);
}

TEST(CsvImport, LabelColumnTimeColumnAndForce) {
  test::TempDir dir("csvimport2");
  test::write_file(dir / "s.csv", "time,ch_a,ch_b,g,f\n10.0,1,1,0,0\n10.5,2,2,0,1\n11.0,3,3,2,2\n11.5,4,4,2,3\n");
  CsvImportOptions o;
  o.rate_hz = 2;
  o.emg_columns = {"ch_b", "ch_a"};
  o.time_column = "time";
  o.label_column = "g";
  o.force_column = "f";
  o.names = {"Re", "CG", "SG"};
  const Recording r = import_csv({dir / "s.csv"}, o);
  EXPECT_EQ(r.emg->t, (std::vector<double>{0.0, 0.5, 1.0, 1.5}));
  EXPECT_EQ(r.labels->gesture, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(r.labels->t_start[1], 1.0);
  EXPECT_DOUBLE_EQ(r.labels->t_end[1], 2.0);
  EXPECT_EQ(r.force->value, (std::vector<double>{0, 1, 2, 3}));
}

TEST(CsvImport, BadFieldsAreNamed) {
  test::TempDir dir("csvimport3");
  test::write_file(dir / "s.csv", "emg_0,g\n1,0\n2,1.5\n");
  CsvImportOptions o;
  o.rate_hz = 100;
  o.label_column = "g";
  const std::string not_a_gesture = test::thrown_message([&] { import_csv({dir / "s.csv"}, o); });
  EXPECT_NE(not_a_gesture.find("s.csv:3: column 'g': 1.5 is not a gesture index"), std::string::npos) << not_a_gesture;
  // Found by fuzzing: an index beyond int's range (undefined behaviour before) and one that would
  // have named 885 million generated classes (out of memory) are refused by line and column.
  for (const char* huge : {"8732732717", "885035032", "1024"}) {
    test::write_file(dir / "h.csv", std::string("emg_0,g\n1,0\n2,") + huge + "\n");
    const std::string m = test::thrown_message([&] { import_csv({dir / "h.csv"}, o); });
    EXPECT_NE(m.find("h.csv:3: column 'g': "), std::string::npos) << huge << ": " << m;
    EXPECT_NE(m.find("is not a gesture index (0, 1, 2, ... 1023)"), std::string::npos) << huge << ": " << m;
  }
  test::write_file(dir / "h.csv", "emg_0,g\n1,0\n2,1023\n");
  EXPECT_EQ(import_csv({dir / "h.csv"}, o).labels->names.size(), 1024u);  // the largest index still imports
  o.label_column.reset();
  o.emg_columns = {"emg_9"};
  const std::string no_such_column = test::thrown_message([&] { import_csv({dir / "s.csv"}, o); });
  EXPECT_NE(no_such_column.find("missing column 'emg_9'"), std::string::npos) << no_such_column;
  o.emg_columns.clear();
  o.rate_hz = 0;
  EXPECT_THROW(import_csv({dir / "s.csv"}, o), ConfigError);
}

}  // namespace
}  // namespace midhmi::io
