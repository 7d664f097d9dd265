//! Connected components of particles joined by pairs (bonds): the bonded bulk and its
//! detached debris.

/// Union–find root with path halving.
fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Cluster label of each of `n` particles joined by `pairs` (indices ≥ n are ignored); two
/// particles share a label if and only if a chain of pairs joins them.
pub fn cluster_labels(n: usize, pairs: impl IntoIterator<Item = (usize, usize)>) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..n).collect();
    for (a, b) in pairs {
        if a < n && b < n {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            if ra != rb {
                parent[ra] = rb;
            }
        }
    }
    (0..n).map(|i| root(&mut parent, i)).collect()
}

/// Whether each particle belongs to the largest cluster (the first one on a tie).
pub fn largest_cluster(labels: &[usize]) -> Vec<bool> {
    let mut size = vec![0usize; labels.len()];
    for &l in labels {
        size[l] += 1;
    }
    let biggest = labels
        .iter()
        .copied()
        .max_by_key(|&l| (size[l], usize::MAX - l));
    labels.iter().map(|&l| Some(l) == biggest).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_of_pairs_make_one_cluster() {
        let labels = cluster_labels(6, [(0, 1), (1, 2), (3, 4), (9, 0)]);
        assert_eq!(labels[0], labels[2]);
        assert_ne!(labels[0], labels[3]);
        assert_eq!(labels[3], labels[4]);
        assert_eq!(
            largest_cluster(&labels),
            vec![true, true, true, false, false, false]
        );
    }
}
