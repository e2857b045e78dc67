// An Ouster capture as the ouster hardware plugin and the offline tools'
// --pcap read it (plugins/hardware/ouster: metadata, pcap records, IPv4
// fragments, both lidar packet profiles, IMU packets, sweep assembly): the
// sensor's metadata JSON, then after the part separator the pcap file.
#include "fuzz_input.hpp"
#include "ouster_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string_view> parts = kestrel::fuzz::split_parts(data, size);
  kestrel::ouster::OusterSourceConfig c;
  c.input = kestrel::ouster::OusterSourceConfig::Input::Pcap;
  c.metadata = kestrel::fuzz::write_scratch("ouster.json", parts[0]);
  c.pcap = kestrel::fuzz::write_scratch("ouster.pcap", parts.size() > 1 ? parts[1] : std::string_view());
  try {
    kestrel::ouster::OusterSource source(c);
    std::vector<kestrel::Scan> scans;
    std::vector<kestrel::ImuSample> imu;
    while (source.step(&scans, &imu)) scans.clear();
  } catch (const std::runtime_error& e) {
    // Every rejection names the metadata or the capture, both in the scratch folder.
    kestrel::fuzz::require_clear(e, kestrel::fuzz::scratch_dir());
  }
  return 0;
}
