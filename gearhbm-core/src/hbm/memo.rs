//! A small keyed store of values computed once and shared (`Arc`): thread-safe with
//! feature `std` (a read-write lock), a `RefCell` without.

use alloc::sync::Arc;
use alloc::vec::Vec;

use crate::error::Result;

#[cfg(feature = "std")]
type Cell<T> = std::sync::RwLock<T>;
#[cfg(not(feature = "std"))]
type Cell<T> = core::cell::RefCell<T>;

/// Values by key, each computed by the first caller that asks for it. Few keys (a
/// linear search).
pub(crate) struct Memo<K, V> {
    cell: Cell<Vec<(K, Arc<V>)>>,
}

impl<K: PartialEq + Copy, V> Memo<K, V> {
    /// A store holding `entries`.
    pub(crate) fn with(entries: Vec<(K, Arc<V>)>) -> Self {
        Memo {
            cell: Cell::new(entries),
        }
    }

    /// The value of `key`, computed by `make` if absent. Two threads that miss at once
    /// both compute it; the first stored is kept, and each caller gets its own, equal
    /// result (the computations are deterministic).
    pub(crate) fn get_or_make(&self, key: K, make: impl FnOnce() -> Result<V>) -> Result<Arc<V>> {
        {
            #[cfg(feature = "std")]
            let v = self
                .cell
                .read()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            #[cfg(not(feature = "std"))]
            let v = self.cell.borrow();
            if let Some((_, x)) = v.iter().find(|(k, _)| *k == key) {
                return Ok(x.clone());
            }
        }
        let new = Arc::new(make()?);
        #[cfg(feature = "std")]
        let mut v = self
            .cell
            .write()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        #[cfg(not(feature = "std"))]
        let mut v = self.cell.borrow_mut();
        if !v.iter().any(|(k, _)| *k == key) {
            v.push((key, new.clone()));
        }
        Ok(new)
    }
}
