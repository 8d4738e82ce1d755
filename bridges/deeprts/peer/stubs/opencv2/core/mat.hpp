// bot-host stub of OpenCV for the Deep RTS peer: the core only names cv::Mat in render(),
// which the peer never calls.
#pragma once
namespace cv {
class Mat {
  public:
    Mat() {}
};
}  // namespace cv
