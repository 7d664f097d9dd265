use super::*;

/// Two materials: grain–grain law 0, grain–wall law 1, wall–wall law 1.
fn table() -> PairTable {
    PairTable {
        count: 2,
        table: vec![0, 1, 1, 1],
        ..Default::default()
    }
}

#[test]
fn one_particle_material_has_one_law_whatever_the_walls() {
    // the walls' material (1) has laws of its own, but no particle is made of it
    assert_eq!(table().uniform_law(&[0, 0, 0]), Some(0));
    assert_eq!(table().uniform_law(&[1, 1]), Some(1));
}

#[test]
fn mixed_materials_groups_or_no_particles_have_no_uniform_law() {
    assert_eq!(table().uniform_law(&[0, 1, 0]), None);
    assert_eq!(table().uniform_law(&[]), None);
    let grouped = PairTable {
        same_group: vec![0, 1, 1, 1],
        ..table()
    };
    assert_eq!(grouped.uniform_law(&[0, 0]), None);
    // one odd particle past the first block of the scan
    let mut many = vec![0u16; 1000];
    many[777] = 1;
    assert_eq!(table().uniform_law(&many), None);
}

/// Row offsets of n particles, the first `dense` of which own `pairs` candidates each.
fn offsets(n: usize, dense: usize, pairs: u32) -> Vec<u32> {
    let mut out = vec![0u32];
    for p in 0..n {
        let own = if p < dense { pairs } else { 0 };
        out.push(out[p] + own);
    }
    out
}

#[test]
fn kernel_items_tile_the_particles_and_share_the_pairs() {
    // a settling pile: the low indices (the bottom) hold all the pairs
    let n = 20_000;
    let off = offsets(n, 5_000, 6);
    let bounds = ContactStore::balanced_bounds(&off, n);
    assert_eq!(bounds.len(), 17);
    assert_eq!((bounds[0], bounds[16]), (0, n));
    assert!(bounds.windows(2).all(|w| w[0] < w[1]));
    // weight = particles + pairs, split by the shares 4, 4, 3, 3, ... (sum 40)
    let weight = |c: usize| {
        let (lo, hi) = (bounds[c], bounds[c + 1]);
        (hi - lo) + (off[hi] - off[lo]) as usize
    };
    let total = n + 30_000;
    for (c, &share) in ContactStore::KERNEL_SHARES.iter().enumerate() {
        let expected = total * share as usize / 40;
        assert!(weight(c).abs_diff(expected) <= 7, "item {c}: {}", weight(c));
    }
    // split by particles alone, the first item would have held 4 times the mean
    assert!(bounds[4] < 5_000);
}

#[test]
fn small_systems_and_stale_lists_get_even_items() {
    assert_eq!(ContactStore::balanced_bounds(&[], 1000), vec![0, 500, 1000]);
    assert_eq!(ContactStore::balanced_bounds(&[0], 0), vec![0, 0]);
    let store = ContactStore::default();
    assert_eq!(store.item_bounds(100), vec![0, 100]);
}

#[test]
fn remote_index_holds_exactly_the_contacts_that_cross_an_item() {
    // a lattice of 100 × 60 touching discs: each owns its left and lower neighbours
    let (nx, ny) = (100, 60);
    let position: Vec<Vector> = (0..nx * ny)
        .map(|i| Vector::new((i % nx) as f64, (i / nx) as f64))
        .collect();
    let radius = vec![0.5; nx * ny];
    let mut store = ContactStore {
        neighbours: NeighbourList::new(tribodem_geometry::NeighbourSettings {
            skin: 0.1,
            range: 0.0,
        }),
        ..Default::default()
    };
    store.rebuild_list(&position, &radius);
    let bounds = store.kernel_bounds.clone();
    assert_eq!(bounds.len(), 13);
    let item = |p: usize| bounds.partition_point(|&b| b <= p) - 1;
    let list = &store.neighbours;
    // the remote contacts take slots in contact order; each partner lists its own
    let mut slot = 0;
    for (k, (&o, &p)) in list.owners.iter().zip(&list.partners).enumerate() {
        let (o, p) = (o as usize, p as usize);
        if item(o) == item(p) {
            continue;
        }
        let (lo, hi) = (
            store.remote_offsets[p] as usize,
            store.remote_offsets[p + 1] as usize,
        );
        assert!(
            store.remote[lo..hi].contains(&(slot as u32)),
            "contact {k}: {o} owns {p}"
        );
        let c = item(o);
        assert!((store.remote_bounds[c]..store.remote_bounds[c + 1]).contains(&slot));
        slot += 1;
    }
    assert!(slot > 0, "some contacts cross an item");
    assert_eq!(slot, store.remote.len());
    assert_eq!(slot, store.remote_force.len());
    assert_eq!(slot, store.remote_torque.len());
    assert!(store.remote_offsets.windows(2).all(|w| w[0] <= w[1]));
    for p in 0..nx * ny {
        let listed =
            &store.remote[store.remote_offsets[p] as usize..store.remote_offsets[p + 1] as usize];
        assert!(listed.windows(2).all(|w| w[0] < w[1]), "ascending for {p}");
    }
}
