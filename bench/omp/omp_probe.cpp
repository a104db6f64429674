// Three probes of a machine's two-thread behaviour, each printed as one line:
// 1. compute: an independent multiply-add loop, the same work on each thread;
// 2. stream: a read-modify-write sweep of N MB per thread (1, 4, 16, 64), the same on each;
// 3. wake: the master works S microseconds alone, then a two-thread region in which each
//    thread works P microseconds; the region's time beyond P is what the team costs.
// Under OMP_WAIT_POLICY=passive a worker that sleeps long enough may let a VM halt its vCPU,
// and waking it then costs far more than a region's bookkeeping (probe 3, S = 200).
#include <omp.h>

#include <cstdio>
#include <vector>

namespace {

double busy(double microseconds) {
  const double start = omp_get_wtime();
  double x = 1.0;
  while (omp_get_wtime() - start < microseconds * 1e-6) x = x * 1.0000001 + 1e-9;
  return x;
}

double compute(long iterations, double seed) {
  double a[8];
  for (int k = 0; k < 8; ++k) a[k] = seed + k;
  for (long i = 0; i < iterations; ++i) {
    for (double& v : a) v = v * 1.0000001 + 1e-9;
  }
  double sum = 0.0;
  for (double v : a) sum += v;
  return sum;
}

void probe_compute() {
  for (int threads = 1; threads <= 2; ++threads) {
    double sum = 0.0;
    const double start = omp_get_wtime();
#pragma omp parallel num_threads(threads) reduction(+ : sum)
    sum += compute(200000000L, omp_get_thread_num());
    std::printf("compute: %d thread(s), the same work each: %.3f s (checksum %g)\n", threads,
                omp_get_wtime() - start, sum);
  }
}

void probe_stream(std::size_t megabytes, int sweeps) {
  for (int threads = 1; threads <= 2; ++threads) {
    double sum = 0.0;
    double start = 0.0;
    double end = 0.0;
#pragma omp parallel num_threads(threads) reduction(+ : sum)
    {
      std::vector<double> v(megabytes * 131072, 1.0);
#pragma omp barrier
#pragma omp master
      start = omp_get_wtime();
      for (int r = 0; r < sweeps; ++r) {
        for (double& x : v) x = x * 1.0000001 + 1.0;
        sum += v[static_cast<std::size_t>(r)];
      }
#pragma omp barrier
#pragma omp master
      end = omp_get_wtime();
    }
    std::printf("stream: %zu MB per thread, %d thread(s): %.3f s, %.1f GB/s per thread (checksum %g)\n", megabytes,
                threads, end - start, 2.0 * static_cast<double>(megabytes) * 1048576.0 * sweeps / (end - start) / 1e9,
                sum);
  }
}

void probe_wake(double serial, double parallel) {
  const int repetitions = 2000;
  double region = 0.0;
  double sum = 0.0;
  for (int i = 0; i < repetitions; ++i) {
    sum += busy(serial);
    const double start = omp_get_wtime();
#pragma omp parallel num_threads(2) reduction(+ : sum)
    sum += busy(parallel);
    region += omp_get_wtime() - start;
  }
  const double mean = region / repetitions * 1e6;
  std::printf("wake: master alone %.0f us, then both %.0f us: region %.1f us, %.1f us beyond the work (checksum %g)\n",
              serial, parallel, mean, mean - parallel, sum);
}

}  // namespace

int main() {
  probe_compute();
  probe_stream(1, 400);
  probe_stream(4, 100);
  probe_stream(16, 25);
  probe_stream(64, 6);
  probe_wake(0, 50);
  probe_wake(50, 50);
  probe_wake(200, 50);
  probe_wake(500, 100);
  return 0;
}
