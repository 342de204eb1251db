#pragma once
// Overlap queries against a fixed set of spheres through a nanoflann k-d
// tree: "does a sphere of radius r at point q overlap any particle?", the
// question insertion and overlap checks ask. Periodic axes are handled by
// also querying the images of q that lie within reach of the box.
//
// nanoflann's adaptor contract: kdtree_get_point_count(), kdtree_get_pt(i, d)
// and kdtree_get_bbox(bbox) (false: let nanoflann compute it).
#include <cstdint>
#include <utility>
#include <vector>

#include <nanoflann.hpp>

#include <graindem/core/domain.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

class sphere_index {
 public:
  sphere_index(const particles& p, const domain& d) : cloud_{&p}, d_(d), tree_(3, cloud_, {16}) {
    max_radius_ = p.max_radius();
    tree_.buildIndex();
  }

  // Indices of particles overlapping the sphere (q, r): |x - q| < R + r,
  // with the periodic image of q nearest each particle.
  std::vector<std::size_t> overlapping(const vec3d& q, double r) const {
    std::vector<std::size_t> out;
    for_each_image(q, r, [&](const vec3d& qi) {
      const double reach = r + max_radius_;
      std::vector<std::pair<std::uint32_t, double>> hits;
      const double pt[3] = {qi.x, qi.y, qi.z};
      tree_.radiusSearch(pt, reach * reach, hits, nanoflann::SearchParams());
      for (const auto& [i, dsq] : hits) {
        const double rs = r + cloud_.p->radius(i);
        if (dsq < rs * rs) out.push_back(i);
      }
    });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  bool overlaps_any(const vec3d& q, double r) const { return !overlapping(q, r).empty(); }

 private:
  struct cloud {
    const particles* p;
    std::size_t kdtree_get_point_count() const { return p->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const {
      return (*p)[static_cast<field>(dim)][i];
    }
    template <class B> bool kdtree_get_bbox(B&) const { return false; }
  };
  using tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, cloud>, cloud, 3>;

  template <class F>
  void for_each_image(const vec3d& q, double r, F&& f) const {
    const double reach = r + max_radius_;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = hi[a] = 0;
      if (!d_.periodic(a)) continue;
      const axis_bounds& b = d_.axes[std::size_t(a)];
      if (component(q, a) - reach < b.lo) hi[a] = 1;
      if (component(q, a) + reach >= b.hi) lo[a] = -1;
    }
    for (int sx = lo[0]; sx <= hi[0]; ++sx)
      for (int sy = lo[1]; sy <= hi[1]; ++sy)
        for (int sz = lo[2]; sz <= hi[2]; ++sz)
          f(vec3d{q.x + sx * d_.length(0), q.y + sy * d_.length(1), q.z + sz * d_.length(2)});
  }

  cloud cloud_;
  domain d_;
  tree tree_;
  double max_radius_ = 0;
};

}  // namespace graindem
