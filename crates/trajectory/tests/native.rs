//! The native `.pctraj` store: round trips, truncation, checksums, size.

mod common;

use common::{header, random_frames, temp_dir, Rng};
use glam::DVec3;
use pancoat_trajectory::{
    Frame, TrajectoryError, TrajectoryReader, TrajectoryWriter, VelocityStorage, WriterOptions,
};

fn write(path: &std::path::Path, tablets: usize, frames: &[Frame], storage: VelocityStorage) {
    let options = WriterOptions {
        velocities: storage,
    };
    let mut writer =
        TrajectoryWriter::create_with(path, &header(tablets), options).expect("create");
    for frame in frames {
        writer.append(frame).expect("append");
    }
    writer.finish().expect("finish");
}

#[test]
fn written_and_reread_file_is_identical() {
    let dir = temp_dir("identical");
    let mut rng = Rng(1);
    let frames = random_frames(&mut rng, 13, 9, true);
    let path = dir.join("a.pctraj");
    write(&path, 13, &frames, VelocityStorage::F64);
    let mut reader = TrajectoryReader::open(&path).expect("open");
    assert_eq!(reader.header(), &header(13));
    assert_eq!(reader.frame_count(), 9);
    assert!(reader.truncation().is_none());
    let back = reader.read_all().expect("read");
    assert_eq!(
        back, frames,
        "f64 storage must give the frames back bit for bit"
    );
    // Writing what was read gives the same bytes.
    let again = dir.join("b.pctraj");
    write(&again, 13, &back, VelocityStorage::F64);
    assert_eq!(
        std::fs::read(&path).expect("test value"),
        std::fs::read(&again).expect("test value")
    );
}

#[test]
fn random_access_reads_the_frame_asked_for() {
    let dir = temp_dir("random-access");
    let mut rng = Rng(2);
    let frames = random_frames(&mut rng, 5, 20, false);
    let path = dir.join("a.pctraj");
    write(&path, 5, &frames, VelocityStorage::Auto);
    let mut reader = TrajectoryReader::open(&path).expect("open");
    assert_eq!(reader.velocity_storage(), VelocityStorage::None);
    for index in [17, 3, 19, 0, 3] {
        assert_eq!(reader.read_frame(index).expect("frame"), frames[index]);
    }
    assert!(matches!(
        reader.read_frame(20),
        Err(TrajectoryError::FrameOutOfRange {
            frame: 20,
            count: 20,
            ..
        })
    ));
}

#[test]
fn auto_storage_keeps_velocities_as_f32() {
    let dir = temp_dir("auto");
    let mut rng = Rng(3);
    let frames = random_frames(&mut rng, 4, 3, true);
    let path = dir.join("a.pctraj");
    write(&path, 4, &frames, VelocityStorage::Auto);
    let mut reader = TrajectoryReader::open(&path).expect("open");
    assert_eq!(reader.velocity_storage(), VelocityStorage::F32);
    for (k, frame) in frames.iter().enumerate() {
        let back = reader.read_frame(k).expect("frame");
        assert_eq!(back.poses, frame.poses);
        let round = |v: &DVec3| DVec3::new(v.x as f32 as f64, v.y as f32 as f64, v.z as f32 as f64);
        let expected: Vec<DVec3> = frame
            .velocities
            .as_ref()
            .expect("test value")
            .iter()
            .map(round)
            .collect();
        assert_eq!(back.velocities.expect("test value"), expected);
        let expected: Vec<DVec3> = frame
            .angular_velocities
            .as_ref()
            .expect("test value")
            .iter()
            .map(round)
            .collect();
        assert_eq!(back.angular_velocities.expect("test value"), expected);
    }
}

#[test]
fn file_cut_at_every_byte_of_its_last_frame_reads_the_whole_frames() {
    let dir = temp_dir("truncated");
    let mut rng = Rng(4);
    let frames = random_frames(&mut rng, 3, 4, true);
    let path = dir.join("full.pctraj");
    write(&path, 3, &frames, VelocityStorage::F32);
    let bytes = std::fs::read(&path).expect("test value");
    // Record size from the spec: 24 + 56 N + 2 * 3 * N * 4 + 4.
    let record = 24 + 56 * 3 + 24 * 3 + 4;
    let last_start = bytes.len() - record;
    let cut_path = dir.join("cut.pctraj");
    for cut in last_start..bytes.len() {
        std::fs::write(&cut_path, &bytes[..cut]).expect("test value");
        let mut reader = TrajectoryReader::open(&cut_path).expect("open cut file");
        assert_eq!(reader.frame_count(), 3, "cut at {cut}");
        let expected_truncation = cut > last_start;
        assert_eq!(
            reader.truncation().is_some(),
            expected_truncation,
            "cut at {cut}"
        );
        if let Some(t) = reader.truncation() {
            assert_eq!(t.whole_frames, 3);
            assert_eq!(t.partial_frame_offset, last_start as u64);
            assert_eq!(t.partial_bytes, (cut - last_start) as u64);
            assert_eq!(t.frame_bytes, record as u64);
        }
        for k in 0..3 {
            let back = reader.read_frame(k).expect("whole frame");
            assert_eq!(back.poses, frames[k].poses, "cut at {cut}, frame {k}");
        }
        assert!(reader.read_frame(3).is_err());
    }
}

#[test]
fn a_corrupted_byte_is_caught_by_the_frame_checksum() {
    let dir = temp_dir("corrupt");
    let mut rng = Rng(5);
    let frames = random_frames(&mut rng, 2, 4, false);
    let path = dir.join("a.pctraj");
    write(&path, 2, &frames, VelocityStorage::None);
    let bytes = std::fs::read(&path).expect("test value");
    let record = 24 + 56 * 2 + 4;
    let frame2 = bytes.len() - 2 * record;
    let bad_path = dir.join("bad.pctraj");
    // Every byte of frame 2: marker, index, time, flags, poses and the CRC.
    for offset in frame2..frame2 + record {
        let mut damaged = bytes.clone();
        damaged[offset] ^= 0x10;
        std::fs::write(&bad_path, &damaged).expect("test value");
        let mut reader = TrajectoryReader::open(&bad_path).expect("open");
        match reader.read_frame(2) {
            Err(TrajectoryError::Checksum {
                frame: 2,
                offset: at,
                ..
            }) => {
                assert_eq!(at, frame2 as u64)
            }
            other => panic!("byte {offset}: expected a checksum error, got {other:?}"),
        }
        for k in [0, 1, 3] {
            assert_eq!(reader.read_frame(k).expect("intact frame"), frames[k]);
        }
    }
}

#[test]
fn a_damaged_header_is_reported() {
    let dir = temp_dir("header");
    let path = dir.join("a.pctraj");
    write(&path, 2, &[], VelocityStorage::None);
    let bytes = std::fs::read(&path).expect("test value");
    let bad = dir.join("bad.pctraj");
    for offset in [0usize, 9, 13, 20, 40] {
        let mut damaged = bytes.clone();
        damaged[offset] ^= 1;
        std::fs::write(&bad, &damaged).expect("test value");
        let error = TrajectoryReader::open(&bad).expect_err("damaged header");
        assert!(
            matches!(
                error,
                TrajectoryError::BadHeader { .. } | TrajectoryError::UnsupportedVersion { .. }
            ),
            "offset {offset}: {error}"
        );
    }
    std::fs::write(&bad, &bytes[..bytes.len() - 1]).expect("test value");
    let error = TrajectoryReader::open(&bad).expect_err("cut header");
    assert!(error.to_string().contains("cut off"), "{error}");
}

#[test]
fn append_checks_the_tablet_count_and_time_order() {
    let dir = temp_dir("append");
    let mut rng = Rng(6);
    let mut writer = TrajectoryWriter::create(&dir.join("a.pctraj"), &header(3)).expect("create");
    let wrong = random_frames(&mut rng, 2, 1, false);
    let error = writer.append(&wrong[0]).expect_err("2 poses for 3 tablets");
    assert!(error.to_string().contains("2 poses"), "{error}");
    let mut frames = random_frames(&mut rng, 3, 2, false);
    writer.append(&frames[1]).expect("append");
    frames[0].time_s = -1.0;
    assert!(writer.append(&frames[0]).is_err(), "time going backwards");
}

#[test]
fn study_size_trajectory_is_well_under_100_mb() {
    // 1000 tablets: measure the bytes 30 frames take and extrapolate to 1200.
    let dir = temp_dir("size");
    let mut rng = Rng(7);
    let frames = random_frames(&mut rng, 1000, 30, false);
    let path = dir.join("a.pctraj");
    write(&path, 1000, &frames, VelocityStorage::Auto);
    let len_30 = std::fs::metadata(&path).expect("test value").len();
    write(&path, 1000, &frames[..10], VelocityStorage::Auto);
    let len_10 = std::fs::metadata(&path).expect("test value").len();
    let per_frame = (len_30 - len_10) as f64 / 20.0;
    let study_bytes = len_10 as f64 + per_frame * 1190.0;
    assert_eq!(per_frame, (24 + 56 * 1000 + 4) as f64);
    assert!(
        study_bytes < 70e6,
        "1200 x 1000 would take {study_bytes} bytes"
    );
}

#[test]
fn random_trajectories_survive_write_and_read() {
    // Property test as a seeded loop (no proptest: lighter build).
    let dir = temp_dir("property");
    let path = dir.join("p.pctraj");
    let mut rng = Rng(0x5eed);
    for case in 0..150 {
        let tablets = rng.below(12);
        let count = rng.below(8);
        let storage = [VelocityStorage::None, VelocityStorage::F64][rng.below(2)];
        let with_velocities = storage == VelocityStorage::F64;
        let mut frames = random_frames(&mut rng, tablets, count, with_velocities);
        for frame in &mut frames {
            frame.time_s = rng.range(-1.0, 1.0) * 1e-300 + frame.time_s * 1e6;
            if with_velocities && rng.below(3) == 0 {
                frame.angular_velocities = None;
            }
            for pose in &mut frame.poses {
                pose.position *= [1e-30, 1.0, 1e30][rng.below(3)];
            }
        }
        write(&path, tablets, &frames, storage);
        let mut reader = TrajectoryReader::open(&path).expect("open");
        assert_eq!(reader.frame_count(), count, "case {case}");
        assert_eq!(reader.read_all().expect("read"), frames, "case {case}");
    }
}

#[test]
fn a_cut_file_resumed_after_its_whole_frames_equals_the_uninterrupted_one() {
    let dir = temp_dir("resume");
    let mut rng = Rng(7);
    let frames = random_frames(&mut rng, 6, 8, true);
    let whole = dir.join("whole.pctraj");
    write(&whole, 6, &frames, VelocityStorage::Auto);
    let bytes = std::fs::read(&whole).expect("written");
    let frame_bytes = TrajectoryReader::open(&whole).expect("open").frame_bytes();
    let header_len = bytes.len() as u64 - 8 * frame_bytes;
    // A run stopped in the middle of frame 5 that had checkpointed after
    // frame 3: resume after 3 frames, write frames 3.. again.
    let cut = dir.join("cut.pctraj");
    std::fs::write(
        &cut,
        &bytes[..(header_len + 5 * frame_bytes + frame_bytes / 2) as usize],
    )
    .expect("cut");
    let mut writer = TrajectoryWriter::resume(&cut, 3).expect("resumes");
    assert_eq!(writer.frames_written(), 3);
    for frame in &frames[3..] {
        writer.append(frame).expect("append");
    }
    writer.finish().expect("finish");
    assert_eq!(std::fs::read(&cut).expect("resumed"), bytes);
    // A frame earlier than the kept ones is refused, as on a fresh writer.
    let mut writer = TrajectoryWriter::resume(&cut, 4).expect("resumes");
    assert!(writer.append(&frames[0]).is_err());
    // More frames than the file holds: refused.
    assert!(TrajectoryWriter::resume(&cut, 9).is_err());
}
