// GeneralizedAlpha::run_following: a derivative-scalar run whose values come from a double run on a
// second thread (IntegratorOptions::derivative_thread). The double run hands over each accepted
// step or substep (its size, its end state and the algorithmic acceleration its Newmark bases used)
// in batches; this thread takes the same steps, the values copied and the derivative parts solved
// for (converge_derivatives): with the element tangents at the step's values when the system has a
// Linearisation, else with the double run's own Newton factorisations, handed over with the steps
// (copied once each, a batch holding at most 4 MB of them beyond its first; where one cannot be
// copied, the derivative side forms its own at the step's values). Internal to ancf;
// included at the end of generalized_alpha_impl.h.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace flexid::ancf {

namespace detail {

// Batches of steps from the double run's thread to the derivative run's, at most kMaxBatches
// waiting (memory stays bounded on long runs); close() ends the stream, stop() releases a waiting
// producer when the consumer gives up.
class FollowedStepQueue {
 public:
  static constexpr size_t kMaxBatches = 8;
  void push(std::vector<FollowedStep>&& batch) {
    std::unique_lock<std::mutex> lock(m_);
    room_.wait(lock, [&] { return batches_.size() < kMaxBatches || stopped_; });
    if (stopped_) return;
    batches_.push_back(std::move(batch));
    ready_.notify_one();
  }
  void close() {
    std::lock_guard<std::mutex> lock(m_);
    closed_ = true;
    ready_.notify_one();
  }
  void stop() {
    std::lock_guard<std::mutex> lock(m_);
    stopped_ = true;
    room_.notify_one();
  }
  bool stopped() {
    std::lock_guard<std::mutex> lock(m_);
    return stopped_;
  }
  // The next batch; empty once the stream is closed and drained.
  std::vector<FollowedStep> pop() {
    std::unique_lock<std::mutex> lock(m_);
    ready_.wait(lock, [&] { return !batches_.empty() || closed_; });
    if (batches_.empty()) return {};
    std::vector<FollowedStep> b = std::move(batches_.front());
    batches_.pop_front();
    room_.notify_one();
    return b;
  }

 private:
  std::mutex m_;
  std::condition_variable ready_, room_;
  std::deque<std::vector<FollowedStep>> batches_;
  bool closed_ = false, stopped_ = false;
};

}  // namespace detail

template <typename System, typename T>
void GeneralizedAlpha<System, T>::follow(const detail::FollowedStep& e) {
  if constexpr (!kIsPlainScalar<T>) {
    const double h = e.h;
    make_bases(h, &e.acc_used);  // the values: the double run's
    a1_ = a_;  // the derivative parts' predictor: the last acceleration's
    detail::set_values(&a1_, e.a);
    // Without a Linearisation: the leader's Newton matrix, or (when it could not be copied) one formed here.
    const auto* newton_factor = static_cast<const typename System::Solver*>(e.newton_factor.get());
    converge_derivatives(h, newton_factor, !detail::LinearisationOf<System>::kPresent && !newton_factor);
    acc1_ = acc_base_ + da_ * a1_;
    q1_ = q_base_ + (h * h * beta_) * acc1_;
    v1_ = v_base_ + (h * gamma_) * acc1_;
    detail::set_values(&q1_, e.q);
    detail::set_values(&v1_, e.v);
    detail::set_values(&acc1_, e.acc);
    acc_ = acc1_;
    std::swap(state_.q, q1_);
    std::swap(state_.v, v1_);
    std::swap(a_, a1_);
    state_.t = e.t;
  }
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::run_following(double t_end, const Observer& observer) {
  if constexpr (!kIsPlainScalar<T>) {
    using detail::FollowedStep;
    GeneralizedAlpha<System, double> leader(sys_, pd_, opt_);
    State<double> s0;
    s0.q = values_of(state_.q);
    s0.v = values_of(state_.v);
    s0.t = state_.t;
    leader.initialize(s0);
    detail::set_values(&a_, leader.acceleration());  // the double run's a0 (Jet divides by reciprocals)
    detail::set_values(&acc_, leader.algorithmic_acceleration());
    detail::FollowedStepQueue queue;
    IntegratorSummary leader_summary;
    std::thread worker([&] {
      constexpr int kStepsPerBatch = 32;
      constexpr size_t kMaxBatchBytes = size_t{4} << 20;  // the Newton factorisations a batch holds
      std::vector<FollowedStep> batch;
      std::shared_ptr<const void> factor;  // the leader's current factorisation, copied once
      int handed_generation = -1;
      size_t batch_bytes = 0;
      leader.set_step_listener([&](double h, const Eigen::VectorXd& acc_used) {
        FollowedStep e;
        e.h = h;
        e.t = leader.state().t;
        e.acc_used = acc_used;
        e.q = leader.state().q;
        e.v = leader.state().v;
        e.a = leader.acceleration();
        e.acc = leader.algorithmic_acceleration();
        if constexpr (!detail::LinearisationOf<System>::kPresent) {
          if (leader.factor_generation_ != handed_generation) {
            const auto snapshot = leader.solver_.snapshot();
            handed_generation = leader.factor_generation_;
            batch_bytes += snapshot ? snapshot->memory_bytes() : 0;
            factor = snapshot;
          }
          e.newton_factor = factor;
        }
        batch.push_back(std::move(e));
      });
      auto fail = [&](const char* what, double t, bool simulation) {
        FollowedStep e;
        e.kind = FollowedStep::kFailed;
        e.what = what;
        e.t = t;
        e.simulation_error = simulation;
        batch.push_back(std::move(e));
      };
      try {
        int steps = 0;
        while (leader.state().t < t_end - 0.5 * opt_.step_s) {
          leader.step();
          FollowedStep done;
          done.kind = FollowedStep::kStepDone;
          done.t = leader.state().t;
          batch.push_back(std::move(done));
          if (++steps == kStepsPerBatch || batch_bytes >= kMaxBatchBytes) {
            if (queue.stopped()) break;
            queue.push(std::move(batch));
            batch.clear();
            steps = 0;
            batch_bytes = 0;
          }
        }
      } catch (const SimulationError& e) {
        fail(e.what(), e.time_reached(), true);
      } catch (const std::exception& e) {
        fail(e.what(), leader.state().t, false);
      }
      if (!batch.empty()) queue.push(std::move(batch));
      queue.close();
      leader_summary = leader.summary();
    });
    struct Join {  // the worker ends whatever this thread does
      detail::FollowedStepQueue& q;
      std::thread& w;
      ~Join() {
        q.stop();
        if (w.joinable()) w.join();
      }
    } join{queue, worker};
    for (std::vector<FollowedStep> batch = queue.pop(); !batch.empty(); batch = queue.pop()) {
      for (const FollowedStep& e : batch) {
        if (e.kind == FollowedStep::kAccepted) {
          follow(e);
        } else if (e.kind == FollowedStep::kStepDone) {
          state_.t = e.t;
          if (observer) observer(state_, a_);
        } else if (e.simulation_error) {
          throw SimulationError(e.what, e.t);
        } else {
          throw std::runtime_error(e.what);
        }
      }
    }
    worker.join();
    const IntegratorSummary own = summary_;
    summary_ = leader_summary;
    summary_.residual_evaluations += own.residual_evaluations;
    summary_.jet_residual_evaluations = own.jet_residual_evaluations;
    summary_.factorizations += own.factorizations;
  }
}

}  // namespace flexid::ancf
