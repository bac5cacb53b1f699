// Built only with Cyclone DDS (tests/ros2/extra.cmake defines MIDHMI_TEST_CYCLONE).
#if MIDHMI_TEST_CYCLONE
#include "ros2_test_dds.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <thread>

namespace midhmi::test {

std::string loopback_cyclone_config(const std::string& trace_file) {
  std::string xml =
      "<CycloneDDS><Domain id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
  if (!trace_file.empty()) xml += "<Tracing><Category>config</Category><OutputFile>" + trace_file + "</OutputFile></Tracing>";
  return xml + "</Domain></CycloneDDS>";
}

int test_domain() { return 1 + int(::getpid() % 230); }

bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TestParticipant::TestParticipant(int domain) {
  const dds_entity_t d = dds_create_domain(dds_domainid_t(domain), loopback_cyclone_config().c_str());
  if (d > 0) domain_ = d;  // else this process has the domain already (a publisher under test): join it
  participant_ = dds_create_participant(dds_domainid_t(domain), nullptr, nullptr);
  EXPECT_GT(participant_, 0) << dds_strretcode(participant_);
}

TestParticipant::~TestParticipant() {
  if (participant_ > 0) dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

namespace {
using CreateEndpoint = dds_entity_t (*)(dds_entity_t, dds_entity_t, const dds_qos_t*, const dds_listener_t*);

// A reliable keep-all reader or writer (`create`: dds_create_reader or
// dds_create_writer) of `participant` on a new topic of `type`.
dds_entity_t reliable_keep_all(dds_entity_t participant, const dds_topic_descriptor_t& type, const std::string& topic,
                               CreateEndpoint create) {
  const dds_entity_t t = dds_create_topic(participant, &type, topic.c_str(), nullptr, nullptr);
  EXPECT_GT(t, 0) << topic << ": " << dds_strretcode(t);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t e = create(participant, t, q, nullptr);
  dds_delete_qos(q);
  EXPECT_GT(e, 0) << topic << ": " << dds_strretcode(e);
  return e;
}
}  // namespace

dds_entity_t TestParticipant::reader(const dds_topic_descriptor_t& type, const std::string& topic) {
  return reliable_keep_all(participant_, type, topic, dds_create_reader);
}

dds_entity_t TestParticipant::writer(const dds_topic_descriptor_t& type, const std::string& topic) {
  return reliable_keep_all(participant_, type, topic, dds_create_writer);
}

std::vector<std::vector<std::uint8_t>> take_serialized(dds_entity_t reader) {
  std::vector<std::vector<std::uint8_t>> out;
  for (;;) {
    ddsi_serdata* data[32] = {};
    dds_sample_info_t info[32];
    const dds_return_t n = dds_takecdr(reader, data, 32, info, 0);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (info[i].valid_data) {
        std::vector<std::uint8_t> bytes(ddsi_serdata_size(data[i]));
        ddsi_serdata_to_ser(data[i], 0, bytes.size(), bytes.data());
        out.push_back(std::move(bytes));
      }
      ddsi_serdata_unref(data[i]);
    }
  }
  return out;
}

int matched(dds_entity_t entity) {
  dds_subscription_matched_status_t s{};
  if (dds_get_subscription_matched_status(entity, &s) == DDS_RETCODE_OK) return int(s.current_count);
  dds_publication_matched_status_t p{};
  if (dds_get_publication_matched_status(entity, &p) == DDS_RETCODE_OK) return int(p.current_count);
  return -1;
}

namespace {

namespace ft = online::ros2_field_type;

class CdrReader {
 public:
  CdrReader(const std::vector<std::uint8_t>& bytes, const std::vector<online::Ros2TypeDescription>& known)
      : bytes_(bytes), known_(known) {}

  void message(const std::string& type, const std::string& prefix, std::vector<std::string>& out) {
    const auto it = std::find_if(known_.begin(), known_.end(), [&](const auto& t) { return t.type_name == type; });
    if (it == known_.end()) {
      ADD_FAILURE() << "no description of " << type;
      return;
    }
    for (const online::Ros2Field& f : it->fields) {
      const std::string path = prefix + f.name;
      if (f.type_id >= ft::unbounded_sequence) {
        const std::uint32_t n = primitive<std::uint32_t>();
        out.push_back(path + ".size=" + std::to_string(n));
        for (std::uint32_t k = 0; k < n && ok_; ++k)
          value(f.type_id - ft::unbounded_sequence, f.nested_type_name, path + "[" + std::to_string(k) + "]", out);
      } else {
        value(f.type_id, f.nested_type_name, path, out);
      }
    }
  }
  // The payload ends where the encapsulation options say: its last two bits count the padding bytes.
  bool at_end() const { return pos_ == bytes_.size() - (bytes_[3] & 3u); }
  bool ok() const { return ok_; }

 private:
  template <class T>
  T primitive() {
    const std::size_t offset = 4;  // alignment counts from the end of the encapsulation header
    pos_ = offset + ((pos_ - offset + sizeof(T) - 1) / sizeof(T)) * sizeof(T);
    T v{};
    if (pos_ + sizeof(T) > bytes_.size()) {
      ok_ = false;
      pos_ = bytes_.size();
      return v;
    }
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  void value(int type_id, const std::string& nested, const std::string& path, std::vector<std::string>& out) {
    std::ostringstream s;
    switch (type_id) {
      case ft::nested:
        message(nested, path + ".", out);
        return;
      case ft::int32:
        s << primitive<std::int32_t>();
        break;
      case ft::uint32:
        s << primitive<std::uint32_t>();
        break;
      case ft::float32:
        s << std::setprecision(9) << primitive<float>();
        break;
      case ft::float64:
        s << std::setprecision(17) << primitive<double>();
        break;
      case ft::boolean:
        s << (primitive<std::uint8_t>() ? "true" : "false");
        break;
      case ft::string: {
        const std::uint32_t n = primitive<std::uint32_t>();  // including the terminating NUL
        if (n == 0 || pos_ + n > bytes_.size() || bytes_[pos_ + n - 1] != 0) {
          ok_ = false;
          pos_ = bytes_.size();
          return;
        }
        s << std::string(reinterpret_cast<const char*>(bytes_.data() + pos_), n - 1);
        pos_ += n;
        break;
      }
      default:
        ADD_FAILURE() << path << ": type id " << type_id << " not handled by the test's reader";
        ok_ = false;
        return;
    }
    out.push_back(path + "=" + s.str());
  }

  const std::vector<std::uint8_t>& bytes_;
  const std::vector<online::Ros2TypeDescription>& known_;
  std::size_t pos_ = 4;
  bool ok_ = true;
};

}  // namespace

std::vector<std::string> read_cdr(const std::vector<std::uint8_t>& bytes, const std::string& type,
                                  const std::vector<online::Ros2TypeDescription>& known) {
  std::vector<std::string> out;
  if (bytes.size() < 4 || bytes[0] != 0x00 || bytes[1] != 0x01) {
    ADD_FAILURE() << "not plain little-endian CDR (encapsulation CDR_LE 00 01): " << bytes.size() << " bytes";
    return out;
  }
  CdrReader r(bytes, known);
  r.message(type, "", out);
  EXPECT_TRUE(r.ok()) << type << ": the bytes end inside the message";
  EXPECT_TRUE(r.at_end()) << type << ": bytes left after the message";
  return out;
}

}  // namespace midhmi::test

#endif  // MIDHMI_TEST_CYCLONE
