#pragma once
// Shared by the PCD and PLY oracle tests, which compare our decoders with PCL's readers (the
// reference; MapStation reads neither format with PCL): PCL datatypes as values, the fields of a
// PCL blob that MapStation keeps, and a blob of many field types to write with PCL's writers.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <initializer_list>
#include <algorithm>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"

namespace mapstation::test::pcl_oracle {

using geometry::PointCloud;
using pcl::PCLPointField;

inline std::size_t datatypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case PCLPointField::INT8:
    case PCLPointField::UINT8: return 1;
    case PCLPointField::INT16:
    case PCLPointField::UINT16: return 2;
    case PCLPointField::INT32:
    case PCLPointField::UINT32:
    case PCLPointField::FLOAT32: return 4;
    default: return 8;
  }
}

template <typename T>
double loadAs(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

inline double load(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case PCLPointField::INT8: return loadAs<std::int8_t>(p);
    case PCLPointField::UINT8: return loadAs<std::uint8_t>(p);
    case PCLPointField::INT16: return loadAs<std::int16_t>(p);
    case PCLPointField::UINT16: return loadAs<std::uint16_t>(p);
    case PCLPointField::INT32: return loadAs<std::int32_t>(p);
    case PCLPointField::UINT32: return loadAs<std::uint32_t>(p);
    case PCLPointField::INT64: return loadAs<std::int64_t>(p);
    case PCLPointField::UINT64: return loadAs<std::uint64_t>(p);
    case PCLPointField::FLOAT32: return loadAs<float>(p);
    default: return loadAs<double>(p);
  }
}

// Stores `value` as `datatype` holds it and returns what a reader gets back.
template <typename T>
double storeAs(std::uint8_t* p, double value) {
  const T v = static_cast<T>(value);
  std::memcpy(p, &v, sizeof v);
  return static_cast<double>(v);
}

inline double store(std::uint8_t* p, std::uint8_t datatype, double value) {
  switch (datatype) {
    case PCLPointField::INT8: return storeAs<std::int8_t>(p, value);
    case PCLPointField::UINT8: return storeAs<std::uint8_t>(p, value);
    case PCLPointField::INT16: return storeAs<std::int16_t>(p, value);
    case PCLPointField::UINT16: return storeAs<std::uint16_t>(p, value);
    case PCLPointField::INT32: return storeAs<std::int32_t>(p, value);
    case PCLPointField::UINT32: return storeAs<std::uint32_t>(p, value);
    case PCLPointField::INT64: return storeAs<std::int64_t>(p, value);
    case PCLPointField::UINT64: return storeAs<std::uint64_t>(p, value);
    case PCLPointField::FLOAT32: return storeAs<float>(p, value);
    default: return storeAs<double>(p, value);
  }
}

inline const PCLPointField* findField(const pcl::PCLPointCloud2& blob, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const auto& f : blob.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

// The fields MapStation keeps (x, y, z; intensity and time by the names the readers prefer) of
// what PCL decoded, non-finite points dropped as readPointCloud does.
inline PointCloud cloudFromBlob(const pcl::PCLPointCloud2& blob) {
  const PCLPointField* fx = findField(blob, {"x"});
  const PCLPointField* fy = findField(blob, {"y"});
  const PCLPointField* fz = findField(blob, {"z"});
  const PCLPointField* fi = findField(blob, {"intensity", "i", "scalar_intensity", "reflectivity"});
  const PCLPointField* ft = findField(blob, {"time", "t", "timestamp", "offset_time"});
  PointCloud cloud;
  if (!fx || !fy || !fz) {
    ADD_FAILURE() << "no x, y, z";
    return cloud;
  }
  const std::size_t n = std::size_t(blob.width) * blob.height;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = blob.data.data() + i * blob.point_step;
    cloud.points.emplace_back(load(p + fx->offset, fx->datatype), load(p + fy->offset, fy->datatype),
                              load(p + fz->offset, fz->datatype));
    if (fi) cloud.intensity.push_back(static_cast<float>(load(p + fi->offset, fi->datatype)));
    if (ft) cloud.time.push_back(load(p + ft->offset, ft->datatype));
  }
  cloud.removeNonFinite();
  return cloud;
}

inline bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

inline void expectSameCloud(const PointCloud& expected, const PointCloud& read) {
  ASSERT_EQ(read.size(), expected.size());
  ASSERT_EQ(read.intensity.size(), expected.intensity.size());
  ASSERT_EQ(read.time.size(), expected.time.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(read.points[i], expected.points[i]) << "point " << i;
    if (read.hasIntensity()) {
      ASSERT_TRUE(same(read.intensity[i], expected.intensity[i])) << "intensity " << i;
    }
    if (read.hasTime()) {
      ASSERT_TRUE(same(read.time[i], expected.time[i])) << "time " << i;
    }
  }
}

struct FieldSpec {
  const char* name;
  std::uint8_t datatype;
  std::uint32_t count;
};

// A value per field, point and element, with repeats so that LZF finds back-references.
inline double valueFor(std::uint8_t datatype, std::size_t field, std::size_t point, std::size_t element) {
  const double g = static_cast<double>((point / 3 * 37 + field * 11 + element * 5) % 997);
  switch (datatype) {
    case PCLPointField::INT8: return std::fmod(g, 256) - 128;
    case PCLPointField::UINT8: return std::fmod(g, 256);
    case PCLPointField::INT16: return g * 30 - 15000;
    case PCLPointField::UINT16: return g * 60;
    case PCLPointField::INT32: return -g * 2e6;
    case PCLPointField::UINT32: return g * 4e6;
    case PCLPointField::INT64: return -g * 1e15;
    case PCLPointField::UINT64: return g * 1e16;
    case PCLPointField::FLOAT32: return g * 0.013 - 5.0;
    default: return g * 1e-3 + 1.7e9;
  }
}

// WIDTH 60 × HEIGHT 25 points with `fields`; `expected` gets x, y, z, intensity, time as stored.
inline pcl::PCLPointCloud2 manyFieldBlob(const std::vector<FieldSpec>& fields, PointCloud& expected) {
  pcl::PCLPointCloud2 blob;
  for (const auto& spec : fields) {
    PCLPointField f;
    f.name = spec.name;
    f.offset = blob.point_step;
    f.datatype = spec.datatype;
    f.count = spec.count;
    blob.fields.push_back(f);
    blob.point_step += static_cast<std::uint32_t>(datatypeSize(spec.datatype) * spec.count);
  }
  blob.width = 60;
  blob.height = 25;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = true;
  const std::size_t n = std::size_t(blob.width) * blob.height;
  blob.data.resize(n * blob.point_step);
  expected = PointCloud();
  expected.points.resize(n);
  expected.intensity.resize(n);
  expected.time.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = blob.data.data() + i * blob.point_step;
    for (std::size_t k = 0; k < blob.fields.size(); ++k) {
      const PCLPointField& f = blob.fields[k];
      for (std::uint32_t e = 0; e < f.count; ++e) {
        const double v = store(p + f.offset + e * datatypeSize(f.datatype), f.datatype, valueFor(f.datatype, k, i, e));
        if (e != 0) continue;
        if (f.name == "x") expected.points[i].x() = v;
        if (f.name == "y") expected.points[i].y() = v;
        if (f.name == "z") expected.points[i].z() = v;
        if (f.name == "intensity") expected.intensity[i] = static_cast<float>(v);
        if (f.name == "t") expected.time[i] = v;
      }
    }
  }
  return blob;
}

// Every file below `root` with extension `ext` must read (`ours`) as PCL reads it (`pcl`).
inline void expectEveryFileReadsAsPclReadsIt(const std::filesystem::path& root, const std::string& ext,
                                             const std::function<PointCloud(const std::filesystem::path&)>& ours,
                                             const std::function<PointCloud(const std::filesystem::path&)>& pcl) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && entry.path().extension() == ext) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no " << ext << " file below " << root;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    expectSameCloud(pcl(file), ours(file));
  }
  std::cout << "compared " << files.size() << " real " << ext << " files with PCL's reader\n";
}

}  // namespace mapstation::test::pcl_oracle
