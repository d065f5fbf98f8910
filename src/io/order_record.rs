//! `order-record.bin`: an order record (`analysis::record`) on disk. A text line
//! `swirl order record 1`, a JSON line with the record's size and cutoff, then one deflate
//! stream: the sample steps (u64), the q6 cells disk by disk as zigzag differences from the
//! disk's previous sample split into a low-byte and a high-byte plane, the neighbour bytes
//! disk by disk, and every disk's sums (per neighbour count: samples u32, q6 sum as f64 bits).
//! All integers little-endian. The differences and planes are what make it small: a disk's q6
//! changes little from one sample to the next.

use crate::analysis::record::{DiskSums, OrderRecord, LAST_BIN, Q6_QUANTUM};
use flate2::read::DeflateDecoder;
use flate2::write::DeflateEncoder;
use flate2::Compression;
use serde::{Deserialize, Serialize};
use std::io::{Read, Write};

pub const FILE_NAME: &str = "order-record.bin";
const MAGIC: &str = "swirl order record 1";

#[derive(Serialize, Deserialize)]
struct Header {
    cutoff: f64,
    disks: usize,
    samples: usize,
    samples_per_cycle: usize,
    q6_quantum: f64,
    edges: Vec<(u32, u64)>,
    first_step: u64,
    last_step: u64,
}

fn zigzag(d: i32) -> u16 {
    ((d << 1) ^ (d >> 31)) as u16
}

fn unzigzag(z: u16) -> i32 {
    let z = z as i32;
    (z >> 1) ^ -(z & 1)
}

/// Whether `bytes` begin as an order record does (its first line).
pub fn is_order_record(bytes: &[u8]) -> bool {
    bytes.starts_with(MAGIC.as_bytes()) && bytes.get(MAGIC.len()) == Some(&b'\n')
}

/// The record as bytes.
pub fn encode(record: &OrderRecord) -> Vec<u8> {
    let (n, m) = (record.disks, record.samples());
    let header = Header {
        cutoff: record.cutoff,
        disks: n,
        samples: m,
        samples_per_cycle: record.samples_per_cycle,
        q6_quantum: Q6_QUANTUM,
        edges: record.edges.clone(),
        first_step: record.steps.first().copied().unwrap_or(0),
        last_step: record.steps.last().copied().unwrap_or(0),
    };
    let mut body = Vec::with_capacity(8 * m + 3 * n * m + n * (LAST_BIN + 1) * 12);
    for s in &record.steps {
        body.extend_from_slice(&s.to_le_bytes());
    }
    let mut high = Vec::with_capacity(n * m);
    for i in 0..n {
        let mut previous = 0i32;
        for k in 0..m {
            let c = record.cells[k * n + i] as i32;
            let z = zigzag(c - previous);
            previous = c;
            body.push(z as u8);
            high.push((z >> 8) as u8);
        }
    }
    body.extend_from_slice(&high);
    for i in 0..n {
        for k in 0..m {
            body.push(record.bonds[k * n + i]);
        }
    }
    for d in &record.sums {
        for bin in 0..=LAST_BIN {
            body.extend_from_slice(&d.samples[bin].to_le_bytes());
            body.extend_from_slice(&d.q6[bin].to_bits().to_le_bytes());
        }
    }
    let mut out = format!(
        "{MAGIC}\n{}\n",
        serde_json::to_string(&header).expect("header serialises")
    )
    .into_bytes();
    let mut encoder = DeflateEncoder::new(&mut out, Compression::best());
    encoder.write_all(&body).expect("writing to memory");
    encoder.finish().expect("writing to memory");
    out
}

/// The record in `bytes`, or what is wrong with them.
pub fn decode(bytes: &[u8]) -> Result<OrderRecord, String> {
    let mut lines = bytes.splitn(3, |&b| b == b'\n');
    if lines.next() != Some(MAGIC.as_bytes()) {
        return Err(format!("not an order record (no first line {MAGIC:?})"));
    }
    let header: Header = lines
        .next()
        .ok_or("no header line")
        .and_then(|h| std::str::from_utf8(h).map_err(|_| "header line is not text"))
        .map_err(str::to_string)
        .and_then(|h| serde_json::from_str(h).map_err(|e| format!("header line: {e}")))?;
    if header.q6_quantum != Q6_QUANTUM {
        return Err(format!(
            "q6 quantum {} (this build reads {Q6_QUANTUM})",
            header.q6_quantum
        ));
    }
    let (n, m) = (header.disks, header.samples);
    let expected = 8 * m + 3 * n * m + n * (LAST_BIN + 1) * 12;
    let mut body = Vec::with_capacity(expected);
    DeflateDecoder::new(lines.next().unwrap_or_default())
        .read_to_end(&mut body)
        .map_err(|e| format!("compressed body: {e}"))?;
    if body.len() != expected {
        return Err(format!(
            "body holds {} bytes, {n} disks × {m} samples need {expected} (cut short?)",
            body.len()
        ));
    }
    let u64_at = |at: usize| u64::from_le_bytes(body[at..at + 8].try_into().expect("8 bytes"));
    let steps: Vec<u64> = (0..m).map(|k| u64_at(8 * k)).collect();
    let (low, rest) = body[8 * m..].split_at(n * m);
    let (high, rest) = rest.split_at(n * m);
    let (bytes_nb, sums_bytes) = rest.split_at(n * m);
    let mut cells = vec![0u16; n * m];
    let mut bonds = vec![0u8; n * m];
    for i in 0..n {
        let mut previous = 0i32;
        for k in 0..m {
            let z = low[i * m + k] as u16 | (high[i * m + k] as u16) << 8;
            previous += unzigzag(z);
            cells[k * n + i] = previous as u16;
            bonds[k * n + i] = bytes_nb[i * m + k];
        }
    }
    let sums = sums_bytes
        .chunks_exact((LAST_BIN + 1) * 12)
        .map(|d| {
            let mut sums = DiskSums::default();
            for (bin, e) in d.chunks_exact(12).enumerate() {
                sums.samples[bin] = u32::from_le_bytes(e[..4].try_into().expect("4 bytes"));
                sums.q6[bin] = f64::from_bits(u64::from_le_bytes(e[4..].try_into().expect("8")));
            }
            sums
        })
        .collect();
    Ok(OrderRecord {
        cutoff: header.cutoff,
        disks: n,
        samples_per_cycle: header.samples_per_cycle,
        steps,
        cells,
        bonds,
        sums,
        edges: header.edges,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zigzag_round_trips_every_difference_of_two_cells() {
        for d in [-20000, -1, 0, 1, 2, 19999, 20000] {
            assert_eq!(unzigzag(zigzag(d)), d);
        }
    }

    #[test]
    fn a_cut_or_foreign_file_is_refused_with_its_reason() {
        assert!(decode(b"hello\n{}\n")
            .unwrap_err()
            .contains("not an order record"));
        let record = OrderRecord {
            cutoff: 1.2,
            disks: 2,
            samples_per_cycle: 1,
            steps: vec![10, 20],
            cells: vec![1, 2, 3, 4],
            bonds: vec![3, 0x84, 5, 6],
            sums: vec![DiskSums::default(); 2],
            edges: vec![(6250, 1)],
        };
        let bytes = encode(&record);
        assert_eq!(decode(&bytes).unwrap(), record);
        let cut = &bytes[..bytes.len() - 4];
        assert!(decode(cut).is_err());
    }
}
