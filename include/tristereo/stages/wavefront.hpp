// The wavefront of column strips that runs one SGM sweep on several threads: who does which
// row of which strip, when, and where the strips' borders lie. What a row computes is
// path_aggregation's (path_aggregation.hpp); this header knows only that a row of a strip reads
// the previous row up to one pixel past its own end.
//
// A sweep is split into column strips that run as a wavefront, strip s one row behind strip
// s-1: a row of strip s starts from strip s-1's horizontal path at their border (that row of
// s-1 done), and its last pixels read the previous row's state of strip s+1's first two pixels
// (only those of s+1 done, so that neighbours overlap by almost a whole row instead of taking
// turns). A border may move a pixel from one row to the next (its left strip chooses, before it
// begins the row, and the two pixels cover a move to the right): strip_borders::adaptive moves
// it towards the strip that keeps the other waiting, since on a shared host one thread often
// runs slower than another, and the strips of a wavefront go at the pace of the slowest. A
// thread kept waiting for a row that no thread has begun does that row itself (take_row), so a
// thread that the host deschedules holds up the others only while it is inside a row. The
// numbers depend neither on the number of strips nor on where their borders lie.
//
// Sweep order: strip 0 and pixel 0 of a span are where the sweep starts (the left edge
// forward, the right edge backward); the caller maps spans to image columns.
#pragma once

#include "../core/config.hpp"

#include <atomic>

#include "../core/executor.hpp"

TRISTEREO_NAMESPACE_BEGIN

// Where the column strips of a sweep on several threads meet (see the top of this file).
enum class strip_borders {
  adaptive,  // equal strips to begin with; each border then moves a pixel a row towards the
             // strip that waits for the other (the host decides each thread's speed)
  fixed,     // equal strips, every row
  wander,    // a pseudo-random step of a pixel or none each row: for tests (the numbers do not
             // depend on where the borders lie)
};

// The pixels of one row of one strip, in sweep order.
struct strip_span {
  int first = 0, last = 0;  // pixels [first, last)
  int previous_last = 0;    // the strip's end in the row before (the next strip's first pixel then)
  int wait_at = 0;  // the pixel before which the row waits for the next strip (wait_for_next);
                    // last - first: it never waits (the last strip)
};

namespace detail {

// The scheduling state of one strip, a cache line of its own: only its strip writes the plain
// fields (neighbours read border every row); any thread may do the strip's next row, so
// everything that lasts from row to row lives here.
struct alignas(64) strip_schedule {
  int border[2] = {0, 0};        // this strip's end, the next one's begin, per row (2 rows)
  int starved_seen = 0;          // the next strip's starved when this one last moved its border
  bool late = false;             // the next strip kept this one waiting in the row before
  std::atomic<int> starved{0};   // rows whose start waited for the strip before
  std::atomic<int> progress{0};  // 2 x rows done, plus 1 while a thread does the next row
  std::atomic<int> head{0};      // rows whose first two pixels (in sweep order) are done
};
static_assert(sizeof(strip_schedule) == 64, "a strip's schedule fills one cache line");

// The end of a strip in row i, from its end in the row before (see strip_borders): late: the
// next strip kept it waiting in the row before; kept_waiting: it kept the next strip waiting
// since it last moved the border. Held to [home - reach, home + reach].
inline int next_border(strip_borders borders, int previous_end, int i, int s, bool late,
                       bool kept_waiting, int home, int reach) noexcept {
  int end = previous_end;
  if (borders == strip_borders::adaptive) {
    end += (late ? 1 : 0) - (kept_waiting ? 1 : 0);
  } else if (borders == strip_borders::wander) {
    const unsigned hash =
        (static_cast<unsigned>(i) * 2654435761u) ^ (static_cast<unsigned>(s) * 40503u);
    end += static_cast<int>((hash >> 20) % 3) - 1;
  }
  return end < home - reach ? home - reach : (end > home + reach ? home + reach : end);
}

// The pixel of a span that first reads the next strip's previous row (its first pixel,
// previous_last, is one past it), waited for also where the border moved left so that the
// strips stay within a row of each other.
inline int wait_pixel(int first, int last, int previous_last, bool last_strip) noexcept {
  const int count = last - first, reach_next = previous_last - 1 - first;
  if (last_strip) return count;
  return reach_next < 0 ? 0 : (reach_next < count ? reach_next : count - 1);
}

}  // namespace detail

// The rows of a sweep over column strips, for any row worker
//     bool row(int i, int s, int strips, const strip_span& span) noexcept
// that does row i of strip s over span (the rows before it are done), calls wait_for_next()
// before pixel span.wait_at and head_done() after its second pixel, and says whether the next
// strip kept it waiting.
class strip_wavefront {
 public:
  static constexpr int max_strips = 64;
  // strips narrower than a few dozen pixels would spend more time waiting than working
  static constexpr int minimum_strip = 48;
  // the narrowest a strip gets when the borders move
  static constexpr int minimum_width = 4;

  // Rows of width pixels, for at most threads strips (1 to max_strips, checked by the caller).
  void configure(int width, int threads) noexcept {
    width_ = width;
    const int widest = (width + minimum_strip - 1) / minimum_strip;
    most_ = threads < widest ? threads : widest;
    if (most_ < 1) most_ = 1;
  }
  void set_borders(strip_borders borders) noexcept { borders_ = borders; }
  strip_borders borders() const noexcept { return borders_; }
  // The strips a sweep would use with this many threads, and the most it can use.
  int strips_for(int threads) const noexcept {
    return threads < most_ ? (threads < 1 ? 1 : threads) : most_;
  }
  int strips() const noexcept { return most_; }

  // Every row [0, rows) of every strip, each once; strips as strips_for() gives them. One strip
  // runs the rows in order on this thread; more run as parallel_for items of the executor, each
  // doing the rows of its strip that no other thread has taken.
  template <class Row, class Executor>
  void run(int rows, int strips, Row& row, Executor& executor) noexcept {
    if (strips == 1) {
      for (int i = 0; i < rows; ++i) row(i, 0, 1, strip_span{0, width_, width_, width_});
      return;
    }
    for (int s = 0; s < strips; ++s) {
      detail::strip_schedule& t = schedule_[s];
      t.progress.store(0, std::memory_order_relaxed);
      t.head.store(0, std::memory_order_relaxed);
      t.starved.store(0, std::memory_order_relaxed);
      t.starved_seen = 0;
      t.late = false;
    }
    executor.parallel_for(strips, [&](int s) {
      std::atomic<int>& progress = schedule_[s].progress;
      for (int p = progress.load(std::memory_order_acquire); p < 2 * rows;
           p = progress.load(std::memory_order_acquire)) {
        if (p & 1)  // another thread does our row (it found us late): wait for it
          wait_until([&] { return progress.load(std::memory_order_acquire) != p; },
                     [] { return false; });
        else
          take_row(p / 2, s, strips, row);
      }
    });
  }

  // Inside row i of strip s (not the last), before pixel span.wait_at: waits until the next
  // strip has done the first two pixels of row i - 1, doing that row itself when no thread has
  // begun it. Whether it had to wait. (Row i - 1 of the next strip needs only row i - 1 of this
  // one, done.)
  template <class Row>
  bool wait_for_next(int i, int s, int strips, Row& row) noexcept {
    detail::strip_schedule& next = schedule_[s + 1];
    const bool late = !reached(next.head, i);
    wait_until([&] { return reached(next.head, i); },
               [&] {
                 return next.progress.load(std::memory_order_relaxed) == 2 * (i - 1) &&
                        take_row(i - 1, s + 1, strips, row);
               });
    return late;
  }
  // Row i of strip s has its first two pixels (in sweep order) done.
  void head_done(int i, int s) noexcept {
    schedule_[s].head.store(i + 1, std::memory_order_release);
  }

 private:
  // Row i of strip s, unless another thread takes it first (false then); the rows before it
  // are done. A row is claimed by moving progress from 2i to 2i + 1, after the strip before has
  // done row i (its horizontal path reaches our border). A thread kept waiting does the row it
  // waits for itself when no thread has claimed it, here for the strip before and in
  // wait_for_next for the next: the waits go one way along the strips (here to the left, there
  // to the right), so a thread is never inside two rows of one strip.
  template <class Row>
  bool take_row(int i, int s, int strips, Row& row) noexcept {
    detail::strip_schedule& t = schedule_[s];
    bool waited = false;
    if (s > 0 && !reached(schedule_[s - 1].progress, 2 * i + 2)) {
      waited = true;
      detail::strip_schedule& before = schedule_[s - 1];
      wait_until([&] { return reached(before.progress, 2 * i + 2); },
                 [&] {
                   return before.progress.load(std::memory_order_relaxed) == 2 * i &&
                          take_row(i, s - 1, strips, row);
                 });
    }
    int unclaimed = 2 * i;
    if (!t.progress.compare_exchange_strong(unclaimed, 2 * i + 1, std::memory_order_acq_rel))
      return false;
    if (waited)
      t.starved.store(t.starved.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    t.late = row(i, s, strips, span_of(i, s, strips));
    t.progress.store(2 * i + 2, std::memory_order_release);
    return true;
  }

  // The pixels of row i of strip s (claimed): it begins where the strip before chose, and
  // chooses its own end within a band that leaves every strip minimum_width pixels.
  strip_span span_of(int i, int s, int strips) noexcept {
    detail::strip_schedule& t = schedule_[s];
    const int begin = s > 0 ? schedule_[s - 1].border[i & 1] : 0;
    const bool last = s + 1 == strips;
    const int home = (s + 1) * width_ / strips, reach = (width_ / strips - minimum_width) / 2;
    const int previous_end = last ? width_ : (i > 0 ? t.border[(i - 1) & 1] : home);
    int end = previous_end;
    if (!last) {
      const int starved = schedule_[s + 1].starved.load(std::memory_order_relaxed);
      end = detail::next_border(borders_, previous_end, i, s, t.late, starved != t.starved_seen,
                                home, reach);
      t.starved_seen = starved;
      t.border[i & 1] = end;
    }
    return {begin, end, previous_end, detail::wait_pixel(begin, end, previous_end, last)};
  }

  int width_ = 0;
  int most_ = 1;
  strip_borders borders_ = strip_borders::adaptive;
  detail::strip_schedule schedule_[max_strips]{};
};

TRISTEREO_NAMESPACE_END
