// bot-host stub of the Deep RTS GUI: the peer runs with `Config::gui` empty, so no GUI is
// ever made; Game.cpp only needs the class names.
#pragma once
#include <opencv2/core/mat.hpp>
#include <stdexcept>
namespace DeepRTS {
class Game;
class Tile;
class BaseGUI {
  public:
    virtual ~BaseGUI() = default;
    virtual void onTileChange(const Tile &) {}
    virtual const cv::Mat &render() const = 0;
};
class Blend2DGUI : public BaseGUI {
  public:
    explicit Blend2DGUI(Game &) { throw std::runtime_error("the Deep RTS peer has no GUI"); }
    const cv::Mat &render() const override { return mat_; }

  private:
    cv::Mat mat_;
};
}  // namespace DeepRTS
