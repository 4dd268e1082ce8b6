//! Stable orderings by index, one sort compiled for them all.

use std::cmp::Ordering;

/// The indices `0..n` in the stable order `cmp` gives them. Every sort of the search goes through
/// this one instance of the standard library's sort: each instance is 4 to 6 KB of the
/// WebAssembly module.
pub(crate) fn sort_order(n: usize, cmp: &dyn Fn(usize, usize) -> Ordering) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| cmp(a, b));
    order
}

/// `items` in the stable order `cmp` gives them (see [`sort_order`]).
pub(crate) fn sorted_by<T>(items: Vec<T>, cmp: impl Fn(&T, &T) -> Ordering) -> Vec<T> {
    let order = sort_order(items.len(), &|a, b| cmp(&items[a], &items[b]));
    let mut slots: Vec<Option<T>> = items.into_iter().map(Some).collect();
    order.iter().filter_map(|&i| slots[i].take()).collect()
}
