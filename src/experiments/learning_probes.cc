#include "src/experiments/learning_probes.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "src/io/text.h"

namespace taskff {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

LearningProbes::LearningProbes(int threads) : threads_(std::max(1, threads)) {}

void LearningProbes::SetLog(const std::string& path, int np) {
  CloseLog();
  log_path_ = path;
  np_ = np;
}

void LearningProbes::CloseLog() {
  if (log_ != nullptr) std::fclose(log_);
  log_ = nullptr;
}

void LearningProbes::Begin(Plant* plant, int task) {
  plant_ = plant;
  task_ = task;
  index_ = 0;
  plant_s_ = 0;
}

void LearningProbes::CheckOpen(const std::string& purpose) const {
  CheckProbePurpose(purpose);
  if (plant_ == nullptr) {
    throw std::logic_error(
        "a learner ran a probe outside Explore (a Probes is valid only during the call it was "
        "handed to; the held-out evaluation runs no probe)");
  }
}

void LearningProbes::Record(const Eigen::Ref<const Eigen::VectorXd>& p,
                            const Eigen::Ref<const Eigen::VectorXd>& u, const std::string& purpose,
                            const TaskResult& r) {
  ++runs_;
  ++index_;
  if (log_path_.empty()) return;
  if (log_ == nullptr) {
    const bool fresh = !std::filesystem::exists(log_path_);
    log_ = std::fopen(log_path_.c_str(), "a");
    if (log_ == nullptr) throw std::runtime_error("cannot write '" + log_path_ + "'");
    if (fresh) {
      std::fprintf(log_, "k,i,purpose");
      for (int j = 0; j < np_; ++j) std::fprintf(log_, ",p%d", j + 1);
      std::fprintf(log_, ",norm_y,norm_u\n");
    }
  }
  std::fprintf(log_, "%d,%d,%s", task_, index_, purpose.c_str());
  for (Eigen::Index i = 0; i < p.size(); ++i) std::fprintf(log_, ",%s", FormatDouble(p[i]).c_str());
  std::fprintf(log_, ",%s,%s\n", FormatDouble(r.ok() ? r.y.norm() : INFINITY).c_str(),
               FormatDouble(u.norm()).c_str());
  std::fflush(log_);  // a killed run leaves a readable file up to its last probe
}

TaskResult LearningProbes::Run(const Eigen::Ref<const Eigen::VectorXd>& p,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               const std::string& purpose) {
  CheckOpen(purpose);
  const auto t0 = std::chrono::steady_clock::now();
  TaskResult r = plant_->Run(p, u);
  plant_s_ += SecondsSince(t0);
  Record(p, u, purpose, r);
  return r;
}

std::vector<std::unique_ptr<Plant>>& LearningProbes::Workers() {
  if (workers_of_ != plant_) {
    workers_.clear();
    for (int t = 0; t < threads_; ++t) {
      workers_.push_back(plant_->Clone());
      workers_.back()->SetMeasurementNoise(0.0, 0);  // the noise comes from plant_, in order
    }
    workers_of_ = plant_;
  }
  return workers_;
}

std::vector<TaskResult> LearningProbes::RunMany(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                                const Eigen::Ref<const Eigen::MatrixXd>& u,
                                                const std::string& purpose) {
  CheckOpen(purpose);
  const Eigen::Index n = p.cols();
  if (u.cols() != n)
    throw std::invalid_argument("probes: " + std::to_string(n) + " tasks and " +
                                std::to_string(u.cols()) + " inputs");
  if (threads_ == 1 || n < 2) return Probes::RunMany(p, u, purpose);
  for (Eigen::Index i = 0; i < n; ++i) {  // bad input refused before any run
    CheckVector(p.col(i), plant_->np(), "probe " + std::to_string(i + 1) + ": p");
    CheckVector(u.col(i), plant_->nu(), "probe " + std::to_string(i + 1) + ": u");
  }
  std::vector<TaskResult> results(n);
  std::vector<std::unique_ptr<Plant>>& workers = Workers();
  std::vector<std::string> errors(workers.size());
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&](std::size_t w) {
    try {
      for (Eigen::Index i = static_cast<Eigen::Index>(w); i < n;
           i += static_cast<Eigen::Index>(workers.size()))
        results[i] = workers[w]->RunWithoutNoise(p.col(i), u.col(i));
    } catch (const std::exception& e) {
      errors[w] = e.what();
    }
  };
  std::vector<std::thread> helpers;
  for (std::size_t w = 1; w < workers.size(); ++w) helpers.emplace_back(work, w);
  work(0);
  for (std::thread& t : helpers) t.join();
  for (const std::string& e : errors)
    if (!e.empty()) throw std::invalid_argument(e);
  plant_s_ += SecondsSince(t0);
  for (Eigen::Index i = 0; i < n; ++i) {
    plant_->AddMeasurementNoise(&results[i]);
    Record(p.col(i), u.col(i), purpose, results[i]);
  }
  return results;
}

}  // namespace taskff
