#pragma once
// Eigen vectors and matrices as JSON arrays, for the robots' request sections.
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <vector>

namespace eelab::api {

inline std::vector<double> to_vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

template <int N>
Eigen::Matrix<double, N, 1> to_eigen(const std::vector<double>& v) {
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = v[i];
  return out;
}

template <int N>
nlohmann::json matrix_json(const Eigen::Matrix<double, N, N>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < N; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < N; ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

template <int N>
Eigen::Matrix<double, N, N> matrix_from(const std::vector<std::vector<double>>& m) {
  Eigen::Matrix<double, N, N> out;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) out(i, j) = m[i][j];
  return out;
}

}  // namespace eelab::api
