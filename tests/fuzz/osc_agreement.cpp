#include "tests/fuzz/osc_agreement.hpp"

#include <cstring>
#include <string_view>

#include <oscpack/osc/OscException.h>
#include <oscpack/osc/OscReceivedElements.h>

namespace curtain::fuzz {

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}
std::uint64_t be64(const std::uint8_t* p) { return std::uint64_t{be32(p)} << 32 | be32(p + 4); }

class Comparer {
 public:
  Comparer(const std::uint8_t* data, std::size_t size, const std::vector<input::ScannedMessage>& layout)
      : data_(data), size_(size), layout_(layout) {}

  std::string run() {
    try {
      packet(reinterpret_cast<const char*>(data_), size_);
    } catch (const osc::Exception& e) {
      return std::string("oscpack threw on a packet the scan approved: ") + e.what();
    }
    if (problem_.empty() && next_ != layout_.size()) {
      problem_ = "oscpack found " + std::to_string(next_) + " messages, the scan " + std::to_string(layout_.size());
    }
    return problem_;
  }

 private:
  std::size_t offset_of(const char* p) const {
    return static_cast<std::size_t>(reinterpret_cast<const std::uint8_t*>(p) - data_);
  }

  void fail(std::string what) {
    if (problem_.empty()) problem_ = "message " + std::to_string(next_) + ": " + std::move(what);
  }

  void packet(const char* p, std::size_t n) {
    const osc::ReceivedPacket received(p, static_cast<osc::osc_bundle_element_size_t>(n));
    if (received.IsBundle()) {
      const osc::ReceivedBundle bundle(received);
      for (auto e = bundle.ElementsBegin(); e != bundle.ElementsEnd() && problem_.empty(); ++e) {
        packet(e->Contents(), static_cast<std::size_t>(e->Size()));
      }
      return;
    }
    message(osc::ReceivedMessage(received), p, n);
  }

  void message(const osc::ReceivedMessage& m, const char* p, std::size_t n) {
    if (next_ >= layout_.size()) return fail("oscpack found a message the scan did not");
    const input::ScannedMessage& want = layout_[next_];
    if (offset_of(p) != want.offset || n != want.size) fail("element at a different place or size");
    if (offset_of(m.AddressPattern()) != want.offset || std::string_view(m.AddressPattern()) != want.address) {
      fail("address differs");
    }
    const std::string_view tags = m.TypeTags() ? std::string_view(m.TypeTags()) : std::string_view();
    if (tags != want.tags) fail("type tags differ");
    std::size_t k = 0;
    for (auto a = m.ArgumentsBegin(); a != m.ArgumentsEnd() && problem_.empty(); ++a, ++k) {
      if (k >= want.arguments.size()) return fail("oscpack has more arguments");
      argument(*a, want.arguments[k]);
    }
    if (problem_.empty() && k != want.arguments.size()) fail("oscpack has fewer arguments");
    ++next_;
  }

  void argument(const osc::ReceivedMessageArgument& a, const input::ScannedArgument& want) {
    if (a.TypeTag() != want.tag) return fail("argument tag differs");
    if (want.offset + want.size > size_) return fail("scan argument beyond the packet");
    const std::uint8_t* at = data_ + want.offset;
    bool same = true;
    switch (want.tag) {
      case 'i':
        same = static_cast<std::uint32_t>(a.AsInt32Unchecked()) == be32(at);
        break;
      case 'f': {
        const float f = a.AsFloatUnchecked();
        std::uint32_t bits = 0;
        std::memcpy(&bits, &f, sizeof bits);
        same = bits == be32(at);
        break;
      }
      case 'c':
        same = static_cast<std::uint8_t>(a.AsCharUnchecked()) == at[3];
        break;
      case 'r':
        same = a.AsRgbaColorUnchecked() == be32(at);
        break;
      case 'm':
        same = a.AsMidiMessageUnchecked() == be32(at);
        break;
      case 'h':
        same = static_cast<std::uint64_t>(a.AsInt64Unchecked()) == be64(at);
        break;
      case 't':
        same = a.AsTimeTagUnchecked() == be64(at);
        break;
      case 'd': {
        const double d = a.AsDoubleUnchecked();
        std::uint64_t bits = 0;
        std::memcpy(&bits, &d, sizeof bits);
        same = bits == be64(at);
        break;
      }
      case 's':
        same = offset_of(a.AsStringUnchecked()) == want.offset;
        break;
      case 'S':
        same = offset_of(a.AsSymbolUnchecked()) == want.offset;
        break;
      case 'b': {
        const void* blob = nullptr;
        osc::osc_bundle_element_size_t blob_size = 0;
        a.AsBlobUnchecked(blob, blob_size);
        same = offset_of(static_cast<const char*>(blob)) == want.offset + 4 &&
               static_cast<std::uint32_t>(blob_size) == be32(at);
        break;
      }
      default:
        break;  // T F N I [ ] carry no bytes
    }
    if (!same) fail(std::string("argument '") + want.tag + "' read from other bytes");
  }

  const std::uint8_t* data_;
  std::size_t size_;
  const std::vector<input::ScannedMessage>& layout_;
  std::size_t next_ = 0;
  std::string problem_;
};

}  // namespace

std::string oscpack_disagreement(const std::uint8_t* data, std::size_t size,
                                 const std::vector<input::ScannedMessage>& layout) {
  return Comparer(data, size, layout).run();
}

}  // namespace curtain::fuzz
