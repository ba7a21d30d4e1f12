//! The process-wide cache of span reductions. Keyed on the span's assembled matrices
//! (interior K, M, the interface coupling, the rail DOFs) and the cut-off: spans that are
//! the same up to a rigid motion (every span of a straight or constant-curvature viaduct)
//! share one reduction, and a rebuilt viaduct or a second run reuses it. The first-level
//! key is a hash of the sparsity structure; candidates are then compared entry by entry
//! (1e-9 of the largest entry), so a hash collision can never return a wrong reduction.

use super::super::error::ViaductError;
use super::reduction::{SpanMatrices, SpanReduction};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Memory the cached reductions may hold, bytes (oldest dropped first beyond it; the
/// newest is always kept). A fine SML shell span reduction is ≈ 100 MB, a beam span's
/// ≈ 5 MB: a 17-span beam transition keeps every distinct span, shell viaducts a few.
const BUDGET: usize = 1 << 30;

#[derive(Default)]
struct Cache {
    entries: HashMap<(u64, u64), Vec<Arc<SpanReduction>>>,
    order: Vec<Arc<SpanReduction>>,
    hits: usize,
    misses: usize,
}

fn cache() -> &'static Mutex<Cache> {
    static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(Cache::default()))
}

/// Counters of the cache: (hits, misses, reductions held).
pub fn cache_stats() -> (usize, usize, usize) {
    let c = cache().lock().unwrap_or_else(|e| e.into_inner());
    (c.hits, c.misses, c.order.len())
}

/// Drop every cached reduction (the counters stay).
pub fn clear_cache() {
    let mut c = cache().lock().unwrap_or_else(|e| e.into_inner());
    c.entries.clear();
    c.order.clear();
}

/// The reduction of `matrices` at `cutoff_hz`, from the cache or computed (and cached).
pub fn reduction(
    matrices: SpanMatrices,
    cutoff_hz: f64,
) -> Result<Arc<SpanReduction>, ViaductError> {
    let key = (matrices.structure_hash(), cutoff_hz.to_bits());
    {
        let mut c = cache().lock().unwrap_or_else(|e| e.into_inner());
        let found = c
            .entries
            .get(&key)
            .and_then(|v| v.iter().find(|r| r.matrices.same_as(&matrices)).cloned());
        if let Some(r) = found {
            c.hits += 1;
            return Ok(r);
        }
    }
    // Computed outside the lock (a long solve must not block other sessions).
    let r = Arc::new(SpanReduction::new(matrices, cutoff_hz)?);
    let mut c = cache().lock().unwrap_or_else(|e| e.into_inner());
    c.misses += 1;
    // Another thread may have reduced the same span meanwhile: keep one copy, so that
    // identical spans always share one reduction.
    let raced = c
        .entries
        .get(&key)
        .and_then(|v| v.iter().find(|x| x.matrices.same_as(&r.matrices)).cloned());
    if let Some(first) = raced {
        return Ok(first);
    }
    c.entries.entry(key).or_default().push(r.clone());
    c.order.push(r.clone());
    while c.order.len() > 1 && c.order.iter().map(|r| r.bytes()).sum::<usize>() > BUDGET {
        let old = c.order.remove(0);
        for v in c.entries.values_mut() {
            v.retain(|x| !Arc::ptr_eq(x, &old));
        }
    }
    Ok(r)
}
