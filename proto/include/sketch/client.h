/* sketchd client: connect to the daemon's socket, receive typed events, close.
 *
 * A small C API in the manner of hidapi's: an opaque handle, a handful of functions,
 * every return convention documented here, error strings owned by the library.
 *
 *   sketch_client* c = sketch_client_connect(NULL, &err);   // default socket
 *   sketch_event ev;
 *   while (sketch_client_next(c, &ev, -1) == 1) { ... }
 *   sketch_client_close(c);
 *
 * Event order, as the daemon guarantees it (docs/protocol.md): SKETCH_EVENT_DEVICE for
 * every device present before anything of that device; STROKE_BEGIN before the first
 * sample of its stroke; STROKE_END after the last one and before that device's
 * DEVICE_REMOVED; seq strictly increasing across the stream.
 *
 * The numbers below are the one definition of the tools, stroke-end reasons, sample flags
 * and pad controls; the C++ vocabulary (sketch/events.hpp) takes its values from here.
 */
#ifndef SKETCH_CLIENT_H
#define SKETCH_CLIENT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sketch_client sketch_client;

enum sketch_event_type {
  SKETCH_EVENT_DEVICE = 1,         /* device: a tablet is present */
  SKETCH_EVENT_DEVICE_REMOVED = 2, /* device.id only */
  SKETCH_EVENT_SAMPLE = 3,         /* sample */
  SKETCH_EVENT_STROKE_BEGIN = 4,   /* stroke */
  SKETCH_EVENT_STROKE_END = 5,     /* stroke */
  SKETCH_EVENT_DROPPED = 6,        /* dropped: this client read too slowly, or a tablet overran its kernel queue */
  SKETCH_EVENT_PAD = 7,            /* pad: a button, ring, strip or dial of the tablet's pad */
  SKETCH_EVENT_PROXIMITY = 8       /* proximity: the pen entered or left proximity */
};

enum sketch_tool { SKETCH_TOOL_PEN = 0, SKETCH_TOOL_ERASER = 1 };

/* Why a stroke ended (sketch_event.u.stroke.reason). */
enum sketch_stroke_end_reason {
  SKETCH_STROKE_END_TIP_UP = 0,
  SKETCH_STROKE_END_PROXIMITY_OUT = 1,
  SKETCH_STROKE_END_TOOL_CHANGE = 2,
  SKETCH_STROKE_END_DEVICE_LOST = 3, /* the tablet was unplugged mid-stroke */
  SKETCH_STROKE_END_END_OF_INPUT = 4 /* the replay ended or sketchd shut down */
};

/* The pad controls (sketch_event.u.pad.control). */
enum sketch_pad_control { SKETCH_PAD_BUTTON = 0, SKETCH_PAD_RING = 1, SKETCH_PAD_STRIP = 2, SKETCH_PAD_DIAL = 3 };

/* State changes carried by a sample (bit mask). */
enum sketch_sample_flags {
  SKETCH_FLAG_PROXIMITY_IN = 1,
  SKETCH_FLAG_PROXIMITY_OUT = 2,
  SKETCH_FLAG_TIP_DOWN = 4,
  SKETCH_FLAG_TIP_UP = 8,
  SKETCH_FLAG_TOOL_CHANGE = 16,
  SKETCH_FLAG_BUTTONS_CHANGE = 32,
  SKETCH_FLAG_SMOOTHED = 64, /* x, y are smoothed (the tablet's settings); C++: Sample::raw_x, raw_y */
  SKETCH_FLAG_DISTANCE = 128, /* the tablet reports hover distance: sample.distance */
  SKETCH_FLAG_TOOL_ID = 256   /* the tablet identifies the tool: sample.tool_serial, sample.tool_type */
};

typedef struct sketch_event {
  int type; /* enum sketch_event_type */
  union {
    struct {
      uint32_t id;
      uint16_t vendor_id, product_id;
      float width_mm, height_mm; /* 0 when unknown */
      int32_t x_max, y_max, pressure_max;
      char name[256]; /* NUL-terminated */
    } device;
    struct {
      uint32_t device;
      uint32_t stroke; /* 0: hover (pen in proximity, tip up) */
      uint64_t seq;
      int64_t t_us; /* CLOCK_MONOTONIC, taken when the report was read */
      double x, y;  /* [0,1] over the active area, origin top-left, y down */
      double pressure; /* [0,1] */
      uint32_t pressure_raw;
      float tilt_x, tilt_y; /* degrees */
      uint32_t buttons;     /* bit 0 barrel, bit 1 secondary, bit 2 third */
      int tool;             /* enum sketch_tool */
      uint32_t flags;       /* enum sketch_sample_flags */
      double distance;      /* with SKETCH_FLAG_DISTANCE: hover distance in [0,1], 0 nearest */
      uint64_t tool_serial; /* with SKETCH_FLAG_TOOL_ID: the pen's serial number (Wacom) */
      uint32_t tool_type;   /* with SKETCH_FLAG_TOOL_ID: the vendor's tool id (Wacom: libwacom's stylus id) */
    } sample;
    struct {
      uint32_t device, stroke;
      int64_t t_us;
      int reason; /* end only: enum sketch_stroke_end_reason */
    } stroke;
    struct {
      uint32_t device;
      int64_t t_us;
      int control;  /* enum sketch_pad_control */
      int32_t index; /* which button, ring, strip or dial (0-based) */
      int32_t value; /* button 1 pressed / 0 released; ring, strip: position in [0, max], -1 released;
                        dial: steps turned (signed) */
      int32_t max;
    } pad;
    struct {
      uint32_t device;
      int64_t t_us;
      int in; /* 1 entered, 0 left */
    } proximity;
    struct {
      uint64_t count;  /* device 0: motion samples this client lost, reading too slowly */
      uint32_t device; /* not 0: this tablet's reports overran the kernel's queue; count 0: unknown */
    } dropped;
  } u;
} sketch_event;

/* Error codes returned (negated) by the functions below. */
enum sketch_client_error {
  SKETCH_CLIENT_OK = 0,
  SKETCH_CLIENT_ESOCKET = 1,   /* cannot create or connect the socket (see errno) */
  SKETCH_CLIENT_EPROTOCOL = 2, /* the daemon sent something malformed */
  SKETCH_CLIENT_EREFUSED = 3,  /* the daemon refused our HELLO (version) */
  SKETCH_CLIENT_ECLOSED = 4,   /* the daemon closed the connection */
  SKETCH_CLIENT_EIO = 5        /* read error (see errno) */
};

/* Connects to `socket_path` (NULL: $XDG_RUNTIME_DIR/sketchd/samples.sock), sends HELLO
 * and waits up to 5 s for WELCOME. Returns a handle, or NULL with *error set (error may
 * be NULL). */
sketch_client* sketch_client_connect(const char* socket_path, int* error);

/* The socket, for poll/epoll integration: readable when sketch_client_next has data. */
int sketch_client_fd(const sketch_client* client);

/* Next event. Returns 1 with *event filled, 0 when timeout_ms passed without one
 * (timeout_ms < 0 waits forever, 0 polls), or a negative sketch_client_error. After an
 * error the only valid call is sketch_client_close. */
int sketch_client_next(sketch_client* client, sketch_event* event, int timeout_ms);

/* Closes the connection and frees the handle; NULL is allowed. */
void sketch_client_close(sketch_client* client);

/* A static English description of an error code (positive or negated). */
const char* sketch_client_strerror(int error);

/* The library's version, "MAJOR.MINOR.PATCH", and the protocol it speaks. */
const char* sketch_client_version(void);

/* The default socket path, into buf (size bytes). Returns buf, or NULL if too small. */
char* sketch_client_default_path(char* buf, unsigned size);

#ifdef __cplusplus
}
#endif

#endif /* SKETCH_CLIENT_H */
