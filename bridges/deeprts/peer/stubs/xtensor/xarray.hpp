// bot-host stub of xtensor for the Deep RTS peer: the core keeps a W x H x 10 observation
// tensor (`Game::state`) that the game rules never read. Writes outside its shape (the
// original does some, e.g. for footprints past the map edge) go to a scratch cell, so the
// stub neither crashes where the original might not nor changes any rule.
#pragma once
#include <cstddef>
#include <initializer_list>
#include <vector>
namespace xt {
enum class layout_type { row_major };
template <class T, layout_type L = layout_type::row_major>
class xarray {
  public:
    using shape_type = std::vector<std::size_t>;
    explicit xarray(const shape_type &shape) : shape_(shape) {
        std::size_t n = 1;
        for (auto s : shape_) n *= s;
        data_.assign(n, T());
    }
    void fill(const T &v) {
        for (auto &d : data_) d = v;
    }
    T &operator()(long i, long j, long k) {
        if (i < 0 || j < 0 || k < 0 || (std::size_t)i >= shape_[0] || (std::size_t)j >= shape_[1] ||
            (std::size_t)k >= shape_[2]) {
            return scratch_;
        }
        return data_[((std::size_t)i * shape_[1] + (std::size_t)j) * shape_[2] + (std::size_t)k];
    }

  private:
    shape_type shape_;
    std::vector<T> data_;
    T scratch_{};
};
}  // namespace xt
