//! Re-baking the fur off the UI thread. The UI sends the latest parameters when they have
//! stopped changing for [`DEBOUNCE`]; one worker thread bakes (pelage-core's rayon bake) and
//! sends back the bake with the hairs to draw as line strips. Requests that queued up while a
//! bake ran are skipped for the newest, so a burst of slider moves costs one bake.

use pelage_core::fur::{self, FurBake, FurParams, Hairs};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::time::{Duration, Instant};

/// How long the parameters must stay unchanged before a re-bake starts.
pub const DEBOUNCE: Duration = Duration::from_millis(300);

/// A finished re-bake.
#[derive(Debug)]
pub struct Baked {
    /// The request number it answers (see [`Rebaker::request`]).
    pub id: u64,
    pub result: Result<(FurBake, Hairs), String>,
    /// Wall time of the bake on the worker.
    pub elapsed: Duration,
}

/// The worker thread and its channels.
#[derive(Debug)]
pub struct Rebaker {
    requests: Option<Sender<(u64, FurParams)>>,
    results: Receiver<Baked>,
    next_id: u64,
    /// The request being baked or queued, if any, with when it was sent.
    pub pending: Option<(u64, Instant)>,
    worker: Option<std::thread::JoinHandle<()>>,
}

impl Rebaker {
    /// Starts the worker; `wake` is called after each bake (to repaint the window).
    pub fn new(wake: impl Fn() + Send + 'static) -> Rebaker {
        let (req_tx, req_rx) = channel::<(u64, FurParams)>();
        let (res_tx, res_rx) = channel();
        let worker = std::thread::Builder::new()
            .name("pelage-rebake".into())
            .spawn(move || {
                while let Ok(mut job) = req_rx.recv() {
                    // Skip to the newest request.
                    while let Ok(newer) = req_rx.try_recv() {
                        job = newer;
                    }
                    let (id, params) = job;
                    let started = Instant::now();
                    let result = bake(&params);
                    let done = Baked {
                        id,
                        result,
                        elapsed: started.elapsed(),
                    };
                    if res_tx.send(done).is_err() {
                        break;
                    }
                    wake();
                }
            })
            .ok();
        Rebaker {
            requests: Some(req_tx),
            results: res_rx,
            next_id: 0,
            pending: None,
            worker,
        }
    }

    /// Queues a bake of `params`; returns its request number.
    pub fn request(&mut self, params: FurParams) -> Result<u64, String> {
        self.next_id += 1;
        let id = self.next_id;
        let sent = self
            .requests
            .as_ref()
            .is_some_and(|tx| tx.send((id, params)).is_ok());
        if !sent {
            return Err("the fur bake thread has stopped".into());
        }
        self.pending = Some((id, Instant::now()));
        Ok(id)
    }

    /// The newest finished bake, if one arrived (older ones are dropped unseen).
    pub fn poll(&mut self) -> Option<Baked> {
        let mut latest = None;
        loop {
            match self.results.try_recv() {
                Ok(b) => latest = Some(b),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    if latest.is_none() && self.pending.is_some() {
                        self.pending = None;
                        return Some(Baked {
                            id: 0,
                            result: Err("the fur bake thread stopped".into()),
                            elapsed: Duration::ZERO,
                        });
                    }
                    break;
                }
            }
        }
        if let Some(b) = &latest
            && self.pending.is_some_and(|(id, _)| id <= b.id)
        {
            self.pending = None;
        }
        latest
    }
}

impl Drop for Rebaker {
    fn drop(&mut self) {
        // Closing the request channel ends the worker's loop after its current bake.
        self.requests = None;
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

/// Validates and bakes; also returns the hairs, which the designer draws as lines.
pub fn bake(params: &FurParams) -> Result<(FurBake, Hairs), String> {
    params.validate().map_err(|e| e.to_string())?;
    let hairs = fur::hairs::generate(params);
    let bake = fur::bake_hairs(params, &hairs, &|_| {});
    Ok((bake, hairs))
}

/// Tracks whether the parameters changed and when, to start a bake [`DEBOUNCE`] after the last
/// change.
#[derive(Debug, Default, Clone, Copy)]
pub struct Debounce {
    changed_at: Option<Instant>,
}

impl Debounce {
    pub fn touch(&mut self, now: Instant) {
        self.changed_at = Some(now);
    }

    /// True once, when the last change is at least [`DEBOUNCE`] old.
    pub fn due(&mut self, now: Instant) -> bool {
        match self.changed_at {
            Some(t) if now.duration_since(t) >= DEBOUNCE => {
                self.changed_at = None;
                true
            }
            _ => false,
        }
    }

    /// Time left until [`Debounce::due`] turns true, if a change is waiting.
    pub fn remaining(&self, now: Instant) -> Option<Duration> {
        self.changed_at
            .map(|t| DEBOUNCE.saturating_sub(now.duration_since(t)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_worker_bakes_the_newest_request() {
        let mut r = Rebaker::new(|| {});
        r.request(FurParams {
            seed: 1,
            ..FurParams::small()
        })
        .unwrap();
        let id = r
            .request(FurParams {
                seed: 2,
                ..FurParams::small()
            })
            .unwrap();
        let deadline = Instant::now() + Duration::from_secs(60);
        let mut got = None;
        while Instant::now() < deadline {
            if let Some(b) = r.poll()
                && b.id == id
            {
                got = Some(b);
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let b = got.expect("no bake arrived");
        let (bake, hairs) = b.result.unwrap();
        assert_eq!(bake.params.seed, 2);
        assert_eq!(bake.volume.slices, 4);
        assert_eq!(hairs.len(), FurParams::small().density as usize);
        assert!(r.pending.is_none());
    }

    #[test]
    fn invalid_parameters_come_back_as_an_error() {
        let e = bake(&FurParams {
            slices: 0,
            ..FurParams::small()
        })
        .unwrap_err();
        assert!(e.contains("slices"), "{e}");
    }

    #[test]
    fn debounce_fires_once_after_the_quiet_time() {
        let mut d = Debounce::default();
        let t0 = Instant::now();
        assert!(!d.due(t0));
        d.touch(t0);
        assert!(!d.due(t0 + Duration::from_millis(100)));
        d.touch(t0 + Duration::from_millis(200));
        assert!(!d.due(t0 + Duration::from_millis(400)));
        assert!(d.due(t0 + Duration::from_millis(501)));
        assert!(!d.due(t0 + Duration::from_millis(900)));
    }
}
