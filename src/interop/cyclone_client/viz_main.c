/* hexapod_cyclone_viz: what RViz or Foxglove on another machine would get from
 * hexapod_state_publisher, read by a second DDS vendor (Eclipse Cyclone DDS, C) with the ROS 2
 * QoS of those tools: robot_description (reliable, transient local) names every joint of the
 * robot; /tf_static holds imu_link and each leg's mount and foot; /tf carries G -> base_link and
 * every joint's link, each of which turns by at least --min-motion-deg while the robot walks;
 * stability_markers draws in frame PREFIX/G a closed support polygon, two COG spheres and the
 * margin text. Exit 0 when all of it was seen before the timeout, 1 otherwise, 2 on bad usage. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "checks.h"
#include "std_msgs/msg/String.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

enum { kMaxJoints = 64, kMaxLegs = 16, kBatch = 16, kName = 128 };

typedef struct joint_watch {
  char frame[kName]; /* PREFIX<joint>_link */
  bool seen;
  double first[4]; /* w x y z */
  double max_turn_deg;
} joint_watch;

typedef struct state {
  const char *ns, *prefix;
  double timeout, min_motion_deg;
  char names_buf[2048];
  const char *names[kMaxJoints];
  size_t n_joints, n_legs;
  char legs[kMaxLegs][kName];
  joint_watch joints[kMaxJoints];
  bool description_ok, static_ok, root_seen;
  size_t tf_messages, marker_arrays;
  bool polygon_seen, text_seen;
  int spheres_max;
  char failure[512];
  FILE *dump; /* --dump: the last /tf_static, /tf and marker array as JSON, for a picture */
  bool dumped_tf, dumped_markers;
} state;

static void dump_transforms(FILE *f, const char *key, const tf2_msgs_msg_dds__TFMessage_ *m) {
  fprintf(f, "{\"%s\": [", key);
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_ *t = &m->transforms._buffer[i];
    const geometry_msgs_msg_dds__Vector3_ *p = &t->transform.translation;
    const geometry_msgs_msg_dds__Quaternion_ *r = &t->transform.rotation;
    fprintf(f, "%s{\"parent\": \"%s\", \"child\": \"%s\", \"t\": [%.9g, %.9g, %.9g], \"q\": [%.9g, %.9g, %.9g, %.9g]}",
            i ? ", " : "", t->header.frame_id, t->child_frame_id, p->x, p->y, p->z, r->w, r->x, r->y, r->z);
  }
  fprintf(f, "]}\n");
}

static void dump_markers(FILE *f, const visualization_msgs_msg_dds__MarkerArray_ *m) {
  fprintf(f, "{\"markers\": [");
  for (uint32_t i = 0; i < m->markers._length; ++i) {
    const visualization_msgs_msg_dds__Marker_ *k = &m->markers._buffer[i];
    fprintf(f, "%s{\"type\": %d, \"frame\": \"%s\", \"position\": [%.9g, %.9g, %.9g], \"color\": [%.3g, %.3g, %.3g], \"text\": \"%s\", \"points\": [",
            i ? ", " : "", (int)k->type, k->header.frame_id, k->pose.position.x, k->pose.position.y, k->pose.position.z,
            k->color.r, k->color.g, k->color.b, k->text ? k->text : "");
    for (uint32_t j = 0; j < k->points._length; ++j)
      fprintf(f, "%s[%.9g, %.9g, %.9g]", j ? ", " : "", k->points._buffer[j].x, k->points._buffer[j].y, k->points._buffer[j].z);
    fprintf(f, "]}");
  }
  fprintf(f, "]}\n");
}

static bool moved(const state *s) {
  for (size_t k = 0; k < s->n_joints; ++k)
    if (!s->joints[k].seen || s->joints[k].max_turn_deg < s->min_motion_deg) return false;
  return true;
}

static void fail(state *s, const char *what) {
  if (s->failure[0] == '\0') snprintf(s->failure, sizeof s->failure, "%s", what);
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void framed(char *out, const state *s, const char *link) { snprintf(out, kName, "%s%s", s->prefix, link); }

static void on_description(state *s, const std_msgs_msg_dds__String_ *m) {
  if (m->data == NULL || strstr(m->data, "<robot ") == NULL) {
    fail(s, "robot_description: not a URDF (no <robot> element)");
    return;
  }
  for (size_t k = 0; k < s->n_joints; ++k) {
    char want[256];
    snprintf(want, sizeof want, "<joint name=\"%s\" type=\"revolute\">", s->names[k]);
    if (strstr(m->data, want) == NULL) {
      char why[300];
      snprintf(why, sizeof why, "robot_description: no revolute joint '%s'", s->names[k]);
      fail(s, why);
      return;
    }
  }
  s->description_ok = true;
}

static bool has_child(const tf2_msgs_msg_dds__TFMessage_ *m, const char *child) {
  for (uint32_t i = 0; i < m->transforms._length; ++i)
    if (strcmp(m->transforms._buffer[i].child_frame_id, child) == 0) return true;
  return false;
}

static void on_static(state *s, const tf2_msgs_msg_dds__TFMessage_ *m) {
  char f[kName];
  framed(f, s, "imu_link");
  bool ok = has_child(m, f);
  for (size_t l = 0; ok && l < s->n_legs; ++l) {
    char link[kName];
    snprintf(link, sizeof link, "%s_mount_link", s->legs[l]);
    framed(f, s, link);
    ok = has_child(m, f);
    snprintf(link, sizeof link, "%s_foot", s->legs[l]);
    framed(f, s, link);
    ok = ok && has_child(m, f);
  }
  if (!ok) fail(s, "/tf_static: imu_link, a leg's mount or a foot is missing (or not prefixed)");
  s->static_ok = ok;
  if (s->dump) dump_transforms(s->dump, "tf_static", m);
}

/* Angle in degrees between two unit quaternions. */
static double turn_deg(const double a[4], const double b[4]) {
  double dot = fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  if (dot > 1.0) dot = 1.0;
  return 2.0 * acos(dot) * 180.0 / M_PI;
}

static void on_tf(state *s, const tf2_msgs_msg_dds__TFMessage_ *m) {
  char G[kName], base[kName];
  framed(G, s, "G");
  framed(base, s, "base_link");
  ++s->tf_messages;
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_ *t = &m->transforms._buffer[i];
    const geometry_msgs_msg_dds__Quaternion_ *r = &t->transform.rotation;
    if (fabs(norm4(r->w, r->x, r->y, r->z) - 1.0) > 1e-6) fail(s, "/tf: a rotation is not a unit quaternion");
    if (strcmp(t->child_frame_id, base) == 0 && strcmp(t->header.frame_id, G) == 0) s->root_seen = true;
    for (size_t k = 0; k < s->n_joints; ++k) {
      joint_watch *j = &s->joints[k];
      if (strcmp(t->child_frame_id, j->frame) != 0) continue;
      const double q[4] = {r->w, r->x, r->y, r->z};
      if (!j->seen) memcpy(j->first, q, sizeof q);
      j->seen = true;
      const double d = turn_deg(j->first, q);
      if (d > j->max_turn_deg) j->max_turn_deg = d;
    }
  }
  if (s->dump && moved(s)) {
    dump_transforms(s->dump, "tf", m);
    s->dumped_tf = true;
  }
}

static void on_markers(state *s, const visualization_msgs_msg_dds__MarkerArray_ *m) {
  char G[kName];
  framed(G, s, "G");
  ++s->marker_arrays;
  int spheres = 0;
  for (uint32_t i = 0; i < m->markers._length; ++i) {
    const visualization_msgs_msg_dds__Marker_ *k = &m->markers._buffer[i];
    if (strcmp(k->header.frame_id, G) != 0) fail(s, "stability_markers: a marker is not in frame PREFIX/G");
    if (k->type == visualization_msgs_msg_Marker_Constants_LINE_STRIP && k->points._length >= 4) {
      const geometry_msgs_msg_dds__Point_ *a = &k->points._buffer[0], *b = &k->points._buffer[k->points._length - 1];
      if (a->x == b->x && a->y == b->y) s->polygon_seen = true;
      else fail(s, "stability_markers: the support polygon is not closed");
    }
    if (k->type == visualization_msgs_msg_Marker_Constants_SPHERE) ++spheres;
    if (k->type == visualization_msgs_msg_Marker_Constants_TEXT_VIEW_FACING && k->text != NULL && strstr(k->text, " mm") != NULL)
      s->text_seen = true;
  }
  if (spheres > s->spheres_max) s->spheres_max = spheres;
  if (s->dump && moved(s)) {
    dump_markers(s->dump, m);
    s->dumped_markers = true;
  }
}


static bool complete(const state *s) {
  return s->description_ok && s->static_ok && s->root_seen && moved(s) && s->polygon_seen && s->text_seen && s->spheres_max >= 2 &&
         (s->dump == NULL || (s->dumped_tf && s->dumped_markers));
}

static dds_qos_t *tool_qos(bool transient_local, int depth) {
  dds_qos_t *q = dds_create_qos();
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1; /* Fast DDS 2.9 reads no XCDR2 */
  dds_qset_data_representation(q, 1, &xcdr1);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  return q;
}

static dds_entity_t reader(dds_entity_t p, const dds_topic_descriptor_t *desc, const char *topic, bool latched, int depth) {
  dds_qos_t *q = tool_qos(latched, depth);
  const dds_entity_t r = dds_create_reader(p, dds_create_topic(p, desc, topic, NULL, NULL), q, NULL);
  dds_delete_qos(q);
  return r;
}

static int parse(int argc, char **argv, state *s) {
  static const struct option longopts[] = {{"namespace", required_argument, NULL, 'n'}, {"frame-prefix", required_argument, NULL, 'f'},
                                           {"joint-names", required_argument, NULL, 'j'}, {"timeout", required_argument, NULL, 't'},
                                           {"min-motion-deg", required_argument, NULL, 'm'}, {"dump", required_argument, NULL, 'd'},
                                           {"help", no_argument, NULL, 'h'},
                                           {NULL, 0, NULL, 0}};
  static char prefix_buf[kName];
  s->ns = "hexapod";
  s->prefix = NULL;
  s->timeout = 30.0;
  s->min_motion_deg = 1.0;
  for (int c; (c = getopt_long(argc, argv, "", longopts, NULL)) != -1;) {
    char *end = NULL;
    switch (c) {
      case 'n': s->ns = optarg; break;
      case 'f': s->prefix = optarg; break;
      case 'd':
        s->dump = fopen(optarg, "w");
        if (s->dump == NULL) return fprintf(stderr, "hexapod_cyclone_viz: cannot write --dump '%s': %s\n", optarg, strerror(errno)), 2;
        break;
      case 'j':
        if (strlen(optarg) >= sizeof s->names_buf) return fprintf(stderr, "hexapod_cyclone_viz: --joint-names is too long\n"), 2;
        strcpy(s->names_buf, optarg);
        s->n_joints = split_names(s->names_buf, s->names, kMaxJoints);
        break;
      case 't':
      case 'm': {
        errno = 0;
        const double v = strtod(optarg, &end);
        if (errno != 0 || end == optarg || *end != '\0' || !isfinite(v) || v <= 0.0 || v > 3600.0)
          return fprintf(stderr, "hexapod_cyclone_viz: --%s '%s' is not a number in (0, 3600]\n", c == 't' ? "timeout" : "min-motion-deg", optarg), 2;
        if (c == 't') s->timeout = v;
        else s->min_motion_deg = v;
        break;
      }
      case 'h':
        printf("usage: hexapod_cyclone_viz --joint-names A,B,... [--namespace NS] [--frame-prefix P] [--timeout S]\n"
               "                           [--min-motion-deg D] [--dump FILE]\n"
               "  --frame-prefix   TF frame prefix (default NS/); --timeout s (default 30); --min-motion-deg (default 1)\n"
               "  --dump           JSON lines of /tf_static, and of /tf and the markers once every joint moved\n"
               "Domain: ROS_DOMAIN_ID (default 0). Cyclone configuration: CYCLONEDDS_URI.\n");
        exit(0);
      default: return 2;
    }
  }
  if (optind != argc) return fprintf(stderr, "hexapod_cyclone_viz: unexpected argument '%s'\n", argv[optind]), 2;
  if (s->n_joints == 0) return fprintf(stderr, "hexapod_cyclone_viz: --joint-names is required (1 to %d names)\n", kMaxJoints), 2;
  if (s->prefix == NULL) {
    snprintf(prefix_buf, sizeof prefix_buf, "%s/", s->ns);
    s->prefix = prefix_buf;
  }
  for (size_t k = 0; k < s->n_joints; ++k) {
    snprintf(s->joints[k].frame, kName, "%s%s_link", s->prefix, s->names[k]);
    const char *u = strchr(s->names[k], '_');
    const size_t len = u ? (size_t)(u - s->names[k]) : strlen(s->names[k]);
    bool known = false;
    for (size_t l = 0; l < s->n_legs; ++l) known = known || (strlen(s->legs[l]) == len && strncmp(s->legs[l], s->names[k], len) == 0);
    if (!known && s->n_legs < kMaxLegs && len < kName) {
      memcpy(s->legs[s->n_legs], s->names[k], len);
      s->legs[s->n_legs++][len] = '\0';
    }
  }
  return 0;
}

int main(int argc, char **argv) {
  static state s;
  const int rc = parse(argc, argv, &s);
  if (rc != 0) return rc;
  const char *env = getenv("ROS_DOMAIN_ID");
  const dds_domainid_t domain = env && *env ? (dds_domainid_t)atoi(env) : 0;
  const dds_entity_t p = dds_create_participant(domain, NULL, NULL);
  if (p < 0) return fprintf(stderr, "hexapod_cyclone_viz: cannot create a participant: %s\n", dds_strretcode(p)), 1;
  char topic[256];
  snprintf(topic, sizeof topic, "rt/%s/robot_description", s.ns);
  const dds_entity_t description = reader(p, &std_msgs_msg_dds__String__desc, topic, true, 1);
  /* tf2's listener QoS: /tf reliable, volatile, depth 100; /tf_static reliable, transient local. */
  const dds_entity_t tf = reader(p, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf", false, 100);
  const dds_entity_t tf_static = reader(p, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf_static", true, 100);
  snprintf(topic, sizeof topic, "rt/%s/stability_markers", s.ns);
  const dds_entity_t markers = reader(p, &visualization_msgs_msg_dds__MarkerArray__desc, topic, false, 5);
  if (description < 0 || tf < 0 || tf_static < 0 || markers < 0) {
    dds_delete(p);
    return fprintf(stderr, "hexapod_cyclone_viz: cannot create the readers (namespace '%s' valid?)\n", s.ns), 1;
  }
  const dds_entity_t all[4] = {description, tf_static, tf, markers};
  const double end = now_s() + s.timeout;
  while (!complete(&s) && s.failure[0] == '\0' && now_s() < end) {
    for (int k = 0; k < 4; ++k) {
      void *samples[kBatch] = {NULL};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(all[k], samples, infos, kBatch, kBatch);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        if (k == 0) on_description(&s, samples[i]);
        if (k == 1) on_static(&s, samples[i]);
        if (k == 2) on_tf(&s, samples[i]);
        if (k == 3) on_markers(&s, samples[i]);
      }
      if (n > 0) dds_return_loan(all[k], samples, n);
    }
    struct timespec t = {0, 2000000L};
    nanosleep(&t, NULL);
  }
  double least = 1e9;
  for (size_t k = 0; k < s.n_joints; ++k)
    if (s.joints[k].max_turn_deg < least) least = s.joints[k].max_turn_deg;
  printf("robot_description: %s\n/tf_static: %s\n/tf: %zu messages, G -> base_link %s, least joint turn %.1f deg\n"
         "stability_markers: %zu arrays, polygon %s, spheres %d, margin text %s\n",
         s.description_ok ? "ok" : "missing", s.static_ok ? "ok" : "missing", s.tf_messages, s.root_seen ? "seen" : "missing",
         least, s.marker_arrays, s.polygon_seen ? "seen" : "missing", s.spheres_max, s.text_seen ? "seen" : "missing");
  dds_delete(p);
  if (s.dump) fclose(s.dump);
  if (s.failure[0] == '\0' && !complete(&s)) fail(&s, "not everything was seen before the timeout");
  if (s.failure[0] != '\0') return fprintf(stderr, "hexapod_cyclone_viz: FAIL %s\n", s.failure), 1;
  printf("hexapod_cyclone_viz: OK\n");
  return 0;
}
