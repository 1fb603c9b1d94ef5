/* In-memory CAN buses for in-process use: a frame sent on a bus is copied into every other endpoint's
 * queue.  Memory is taken at hub creation and at open; send and receive never allocate.  Single thread. */
#include "legboard/can_transport_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { CAN_MEM_NAME_LEN = 32 };

typedef struct can_mem_endpoint {
  can_transport* owner; /* NULL when the slot is free */
  struct can_frame* queue;
  int head, count;
} can_mem_endpoint;

typedef struct can_mem_bus {
  char name[CAN_MEM_NAME_LEN];
  can_mem_endpoint* endpoints;
} can_mem_bus;

struct can_mem_hub {
  int max_buses, max_endpoints, queue_frames;
  can_mem_bus* buses;
  struct can_frame* storage;
};

typedef struct can_mem_link {
  can_mem_hub* hub;
  can_mem_bus* bus;
  can_mem_endpoint* self;
} can_mem_link;

can_mem_hub* can_mem_hub_create(int max_buses, int max_endpoints, int queue_frames) {
  can_mem_hub* h;
  int b, e;
  if (max_buses <= 0 || max_endpoints <= 0 || queue_frames <= 0) return NULL;
  h = (can_mem_hub*)calloc(1, sizeof *h);
  if (!h) return NULL;
  h->max_buses = max_buses;
  h->max_endpoints = max_endpoints;
  h->queue_frames = queue_frames;
  h->buses = (can_mem_bus*)calloc((size_t)max_buses, sizeof *h->buses);
  h->storage = (struct can_frame*)calloc((size_t)max_buses * (size_t)max_endpoints * (size_t)queue_frames,
                                         sizeof *h->storage);
  if (!h->buses || !h->storage) {
    can_mem_hub_destroy(h);
    return NULL;
  }
  for (b = 0; b < max_buses; ++b) {
    h->buses[b].endpoints = (can_mem_endpoint*)calloc((size_t)max_endpoints, sizeof(can_mem_endpoint));
    if (!h->buses[b].endpoints) {
      can_mem_hub_destroy(h);
      return NULL;
    }
    for (e = 0; e < max_endpoints; ++e)
      h->buses[b].endpoints[e].queue = h->storage + ((size_t)b * (size_t)max_endpoints + (size_t)e) * (size_t)queue_frames;
  }
  return h;
}

void can_mem_hub_destroy(can_mem_hub* h) {
  int b;
  if (!h) return;
  if (h->buses)
    for (b = 0; b < h->max_buses; ++b) free(h->buses[b].endpoints);
  free(h->buses);
  free(h->storage);
  free(h);
}

static int mem_send(can_transport* t, const struct can_frame* f) {
  can_mem_link* l = (can_mem_link*)t->impl;
  int e;
  for (e = 0; e < l->hub->max_endpoints; ++e) {
    can_mem_endpoint* ep = &l->bus->endpoints[e];
    can_transport* peer = ep->owner;
    if (!peer || (ep == l->self && !t->opt.receive_own)) continue;
    if (!can_transport_id_accepted(&peer->opt, f->can_id)) {
      peer->stats.rx_filtered++;
      continue;
    }
    if (ep->count == l->hub->queue_frames) {
      peer->stats.rx_overflow++;
      continue;
    }
    ep->queue[(ep->head + ep->count) % l->hub->queue_frames] = *f;
    ep->count++;
  }
  return 0;
}

static int mem_recv(can_transport* t, struct can_frame* f, int timeout_ms) {
  can_mem_link* l = (can_mem_link*)t->impl;
  can_mem_endpoint* ep = l->self;
  (void)timeout_ms; /* one thread: nothing can arrive while we wait */
  if (ep->count == 0) return 0;
  *f = ep->queue[ep->head];
  ep->head = (ep->head + 1) % l->hub->queue_frames;
  ep->count--;
  return 1;
}

static void mem_close(can_transport* t) {
  can_mem_link* l = (can_mem_link*)t->impl;
  if (l) {
    l->self->owner = NULL;
    l->self->count = 0;
    l->self->head = 0;
    free(l);
  }
  t->impl = NULL;
}

static const can_transport_ops k_mem_ops = {mem_send, mem_recv, mem_close};

int can_mem_open(can_transport* t, const char* bus, char* err, size_t err_len) {
  can_mem_hub* h = t->opt.mem_hub;
  can_mem_bus* found = NULL;
  can_mem_link* l;
  int b, e;
  if (!h) {
    snprintf(err, err_len, "mem:%s: no in-memory hub given in the transport options", bus);
    return -1;
  }
  if (strlen(bus) >= CAN_MEM_NAME_LEN) {
    snprintf(err, err_len, "mem:%s: bus name too long", bus);
    return -1;
  }
  for (b = 0; b < h->max_buses && !found; ++b)
    if (strcmp(h->buses[b].name, bus) == 0) found = &h->buses[b];
  for (b = 0; b < h->max_buses && !found; ++b)
    if (h->buses[b].name[0] == '\0') {
      found = &h->buses[b];
      strcpy(found->name, bus);
    }
  if (!found) {
    snprintf(err, err_len, "mem:%s: hub has no free bus (max %d)", bus, h->max_buses);
    return -1;
  }
  for (e = 0; e < h->max_endpoints; ++e)
    if (!found->endpoints[e].owner) break;
  if (e == h->max_endpoints) {
    snprintf(err, err_len, "mem:%s: bus has no free endpoint (max %d)", bus, h->max_endpoints);
    return -1;
  }
  l = (can_mem_link*)calloc(1, sizeof *l);
  if (!l) {
    snprintf(err, err_len, "mem:%s: out of memory", bus);
    return -1;
  }
  l->hub = h;
  l->bus = found;
  l->self = &found->endpoints[e];
  l->self->owner = t;
  l->self->head = l->self->count = 0;
  t->impl = l;
  t->ops = &k_mem_ops;
  t->fd = -1;
  return 0;
}
