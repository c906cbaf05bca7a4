#include "simulate/worker_pool.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

namespace isu {
namespace {

struct Job {
  const std::function<void()>* task;
  int unstarted, unfinished;
};

class Pool {
 public:
  void run(int copies, const std::function<void()>& task) {
    auto job = std::make_shared<Job>(Job{&task, copies, copies});
    std::unique_lock<std::mutex> lock(mutex_);
    queue_.push_back(job);
    unstarted_ += copies;
    // Every copy gets a thread at once: a worker for each copy not yet taken.
    for (; idle_ < unstarted_; ++idle_) std::thread([this] { work(); }).detach();
    work_ready_.notify_all();
    job_done_.wait(lock, [&] { return job->unfinished == 0; });
  }

 private:
  void work() {
    in_worker = true;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      work_ready_.wait(lock, [&] { return !queue_.empty(); });
      const std::shared_ptr<Job> job = queue_.front();
      if (--job->unstarted == 0) queue_.pop_front();
      --unstarted_;
      --idle_;
      lock.unlock();
      (*job->task)();
      lock.lock();
      ++idle_;
      if (--job->unfinished == 0) job_done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable work_ready_, job_done_;
  std::deque<std::shared_ptr<Job>> queue_;
  int unstarted_ = 0, idle_ = 0;  // copies not yet taken; workers waiting (or starting)

 public:
  static thread_local bool in_worker;
};

thread_local bool Pool::in_worker = false;

}  // namespace

void run_on_workers(int copies, const std::function<void()>& task) {
  if (copies <= 1 || Pool::in_worker) {
    for (int i = 0; i < copies; ++i) task();
    return;
  }
  // Never destroyed: its workers wait on it until the process ends.
  static Pool* pool = new Pool;
  pool->run(copies, task);
}

}  // namespace isu
