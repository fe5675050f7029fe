//! `sandsim run --record FILE.mcap`: the bridge's messages written to an MCAP
//! file, each channel with its `ros2msg` schema and the messages in ROS 2's
//! CDR encoding (the 4-byte little-endian encapsulation header, then the
//! CDR body), as ROS 2 bags and Foxglove Studio read them.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use byteorder::LittleEndian;
use serde::Serialize;

use crate::msg::RosMessage;

/// CDR, little endian: the encapsulation header DDS puts before a message.
const CDR_LE: [u8; 4] = [0, 1, 0, 0];

/// What can go wrong while recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file cannot be created or written.
    #[error("{file}: {message}")]
    Write {
        /// The MCAP file.
        file: PathBuf,
        /// Why.
        message: String,
    },
}

/// An MCAP file being written.
pub struct Recorder {
    file: PathBuf,
    writer: mcap::Writer<BufWriter<File>>,
    /// Channel id of each topic.
    channels: BTreeMap<String, u16>,
    /// Schema id of each message type.
    schemas: BTreeMap<String, u16>,
    sequence: u32,
}

impl Recorder {
    /// Creates (or truncates) `file`, and the folders above it.
    pub fn create(file: &Path) -> Result<Recorder, RecordError> {
        let fail = |e: &dyn std::fmt::Display| RecordError::Write {
            file: file.to_path_buf(),
            message: e.to_string(),
        };
        if let Some(parent) = file.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| fail(&e))?;
        }
        let out = File::create(file).map_err(|e| fail(&e))?;
        let writer = mcap::WriteOptions::new()
            .profile("ros2")
            .create(BufWriter::new(out))
            .map_err(|e| fail(&e))?;
        Ok(Recorder {
            file: file.to_path_buf(),
            writer,
            channels: BTreeMap::new(),
            schemas: BTreeMap::new(),
            sequence: 0,
        })
    }

    /// Writes `message` on `topic` (e.g. `/clock`) at `time_ns` (simulation
    /// time, ns, as log and publish time).
    pub fn record<M: RosMessage + Serialize>(
        &mut self,
        topic: &str,
        time_ns: u64,
        message: &M,
    ) -> Result<(), RecordError> {
        let fail = |e: &dyn std::fmt::Display| RecordError::Write {
            file: self.file.clone(),
            message: e.to_string(),
        };
        let channel = match self.channels.get(topic) {
            Some(&c) => c,
            None => {
                let schema = match self.schemas.get(&M::schema_name()) {
                    Some(&s) => s,
                    None => {
                        let s = self
                            .writer
                            .add_schema(&M::schema_name(), "ros2msg", M::schema().as_bytes())
                            .map_err(|e| fail(&e))?;
                        self.schemas.insert(M::schema_name(), s);
                        s
                    }
                };
                let c = self
                    .writer
                    .add_channel(schema, topic, "cdr", &BTreeMap::new())
                    .map_err(|e| fail(&e))?;
                self.channels.insert(topic.to_string(), c);
                c
            }
        };
        let mut data = CDR_LE.to_vec();
        data.extend(cdr_encoding::to_vec::<M, LittleEndian>(message).map_err(|e| fail(&e))?);
        self.sequence += 1;
        self.writer
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: channel,
                    sequence: self.sequence,
                    log_time: time_ns,
                    publish_time: time_ns,
                },
                &data,
            )
            .map_err(|e| fail(&e))
    }

    /// Writes the summary and closes the file.
    pub fn finish(mut self) -> Result<(), RecordError> {
        let file = self.file.clone();
        self.writer.finish().map_err(|e| RecordError::Write {
            file,
            message: e.to_string(),
        })?;
        Ok(())
    }
}
