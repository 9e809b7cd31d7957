//! Disjoint sets with union by rank and path halving (Tarjan, "Efficiency
//! of a Good But Not Linear Set Union Algorithm", J. ACM 22(2), 1975): the
//! connected components of a roadmap as edges arrive.

/// A union-find structure on the elements `0..len()`.
///
/// ```
/// use armplan::graph::UnionFind;
///
/// let mut uf = UnionFind::new(5);
/// assert!(uf.union(0, 1));
/// assert!(uf.union(3, 4));
/// assert!(!uf.union(1, 0)); // already joined
/// assert!(uf.connected(0, 1) && !uf.connected(1, 3));
/// assert_eq!(uf.components(), 3);
/// ```
#[derive(Debug, Clone, Default)]
pub struct UnionFind {
    parent: Vec<usize>,
    rank: Vec<u8>,
    components: usize,
}

impl UnionFind {
    /// `n` singleton sets.
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
            rank: vec![0; n],
            components: n,
        }
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Whether there are no elements.
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// Adds a singleton set and returns its element.
    pub fn push(&mut self) -> usize {
        self.parent.push(self.parent.len());
        self.rank.push(0);
        self.components += 1;
        self.parent.len() - 1
    }

    /// The representative of `x`'s set (`None` when out of range).
    pub fn find(&mut self, mut x: usize) -> Option<usize> {
        if x >= self.parent.len() {
            return None;
        }
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        Some(x)
    }

    /// Joins the sets of `a` and `b`; `true` when they were apart (false also
    /// when an element is out of range).
    pub fn union(&mut self, a: usize, b: usize) -> bool {
        let (Some(ra), Some(rb)) = (self.find(a), self.find(b)) else {
            return false;
        };
        if ra == rb {
            return false;
        }
        let (hi, lo) = if self.rank[ra] >= self.rank[rb] {
            (ra, rb)
        } else {
            (rb, ra)
        };
        self.parent[lo] = hi;
        if self.rank[hi] == self.rank[lo] {
            self.rank[hi] = self.rank[hi].saturating_add(1);
        }
        self.components -= 1;
        true
    }

    /// Whether `a` and `b` are in the same set.
    pub fn connected(&mut self, a: usize, b: usize) -> bool {
        matches!((self.find(a), self.find(b)), (Some(x), Some(y)) if x == y)
    }

    /// Number of disjoint sets.
    pub fn components(&self) -> usize {
        self.components
    }
}
