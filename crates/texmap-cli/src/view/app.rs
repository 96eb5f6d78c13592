//! The application: the winit event loop run until the window closes, and
//! its handler (`App`), which opens the window's `View`, passes it the
//! window's events, opens it again after a lost device, and keeps frames
//! coming while it is shown.

use super::gpu::first_line;
use super::window::{View, MINIMISED_POLL};
use super::{NoDisplay, Start};
use anyhow::{anyhow, Result};
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::WindowId;

pub fn run(start: Start) -> Result<()> {
    let event_loop = EventLoop::new().map_err(|e| NoDisplay(first_line(&e.to_string())))?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let mut app = App {
        start: Some(start),
        view: None,
        result: Ok(()),
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| anyhow!("event loop: {e}"))?;
    app.result
}

struct App {
    start: Option<Start>,
    view: Option<View>,
    result: Result<()>,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let Some(start) = self.start.take() else {
            return;
        };
        match View::new(event_loop, start) {
            Ok(v) => {
                v.gpu.window.request_redraw();
                self.view = Some(v);
            }
            Err(e) => {
                self.result = Err(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(view) = self.view.as_mut() else {
            return;
        };
        match view.on_event(event_loop, event) {
            Ok(true) if view.gpu.ctx.is_lost() => {
                let view = self.view.take().expect("checked above");
                match view.reopen(event_loop) {
                    Ok(v) => {
                        v.gpu.window.request_redraw();
                        self.view = Some(v);
                    }
                    Err(e) => {
                        self.result = Err(e.context("reopening the GPU device after it was lost"));
                        event_loop.exit();
                    }
                }
            }
            Ok(true) => {}
            Ok(false) => event_loop.exit(),
            Err(e) => {
                self.result = Err(e);
                event_loop.exit();
            }
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Draw continuously while shown (the overlay's frame time is the
        // point); minimised or occluded, wait for events without spinning,
        // and look again now and then for a restore no event announces.
        if let Some(v) = &mut self.view {
            if v.shown() {
                v.gpu.window.request_redraw();
                event_loop.set_control_flow(ControlFlow::Wait);
            } else {
                event_loop
                    .set_control_flow(ControlFlow::WaitUntil(Instant::now() + MINIMISED_POLL));
            }
        }
    }
}
