// The byte14 item (compressor version 3): the extra bytes after the standard fields of a LAS 1.4
// record. Every byte is a layer of its own, coded as its difference (mod 256) from the same
// byte of the last point of the same scanner channel.
#include "laz_chunk_codec.hpp"
#include "laz_layered_items.hpp"

namespace mapstation::io::detail::laz {
namespace {

struct ByteChannel {
  std::vector<std::uint8_t> last;
  // One 256-symbol model per byte, made when the byte is first coded: a decoder never makes
  // them for layers the chunk leaves out (a record may have thousands of constant extra bytes).
  std::vector<std::unique_ptr<SymbolModel>> models;
  explicit ByteChannel(std::vector<std::uint8_t> from) : last(std::move(from)), models(last.size()) {}
  SymbolModel& model(std::size_t i) { return lazyModel(models[i], 256); }
};

class Byte14Coder final : public LayeredItemCoder {
 public:
  explicit Byte14Coder(std::size_t count) : count_(count), present_(count), changed_(count) {}
  std::size_t layerCount() const override { return count_; }
  const char* layerName(std::size_t) const override { return "extra byte"; }

  void beginDecode(const std::uint8_t* first, const LayerBytes* layers, unsigned& channel) override {
    dec_.assign(count_, ArithmeticDecoder());
    for (std::size_t i = 0; i < count_; ++i) {
      present_[i] = layers[i].size > 0;
      if (present_[i]) dec_[i].start(layers[i].data, layers[i].size);
    }
    start(first, channel);
  }
  void decode(std::uint8_t* out, unsigned& channel) override {
    std::vector<std::uint8_t>& last = follow(channel);
    ByteChannel& ch = *channels_[current_];
    for (std::size_t i = 0; i < count_; ++i) {
      if (present_[i]) last[i] = foldByte(last[i] + static_cast<int>(dec_[i].decodeSymbol(ch.model(i))));
      out[i] = last[i];
    }
  }
  int overranLayer() const override {
    for (std::size_t i = 0; i < count_; ++i) {
      if (present_[i] && dec_[i].overran()) return static_cast<int>(i);
    }
    return -1;
  }

  void beginEncode(const std::uint8_t* first, unsigned& channel) override {
    enc_.clear();
    for (std::size_t i = 0; i < count_; ++i) enc_.push_back(std::make_unique<ArithmeticEncoder>());
    changed_.assign(count_, false);
    start(first, channel);
  }
  void encode(const std::uint8_t* record, unsigned& channel) override {
    std::vector<std::uint8_t>& last = follow(channel);
    ByteChannel& ch = *channels_[current_];
    for (std::size_t i = 0; i < count_; ++i) {
      const int diff = int(record[i]) - int(last[i]);
      if (diff != 0) changed_[i] = true;
      enc_[i]->encodeSymbol(ch.model(i), foldByte(diff));
      last[i] = record[i];
    }
  }
  std::vector<std::string> finishEncode() override {
    std::vector<std::string> layers(count_);
    for (std::size_t i = 0; i < count_; ++i) {
      std::string bytes = enc_[i]->finish();
      if (changed_[i]) layers[i] = std::move(bytes);
    }
    return layers;
  }

 private:
  void start(const std::uint8_t* first, unsigned channel) {
    for (auto& c : channels_) c.reset();
    current_ = channel & 3;
    channels_[current_] = std::make_unique<ByteChannel>(std::vector<std::uint8_t>(first, first + count_));
  }
  // Switches to the context handed over and returns the bytes to predict from and update; a new
  // channel starts from the bytes the previous one had last. As in rgb14, on a switch to a
  // channel seen before this one point still uses (and updates) the previous channel's bytes,
  // with the new channel's models: what LASzip does, so what LAZ files hold.
  std::vector<std::uint8_t>& follow(unsigned channel) {
    channel &= 3;
    ByteChannel* last_owner = channels_[current_].get();
    if (channel != current_) {
      current_ = channel;
      if (!channels_[channel]) {
        channels_[channel] = std::make_unique<ByteChannel>(last_owner->last);
        last_owner = channels_[channel].get();
      }
    }
    return last_owner->last;
  }

  std::size_t count_;
  std::array<std::unique_ptr<ByteChannel>, 4> channels_;
  unsigned current_ = 0;
  std::vector<ArithmeticDecoder> dec_;
  std::vector<bool> present_;
  std::vector<std::unique_ptr<ArithmeticEncoder>> enc_;
  std::vector<bool> changed_;
};

}  // namespace

std::unique_ptr<LayeredItemCoder> makeByte14Coder(std::size_t count) { return std::make_unique<Byte14Coder>(count); }

}  // namespace mapstation::io::detail::laz
