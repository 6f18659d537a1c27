/* SPDX-License-Identifier: MIT */
/*
 * SocketCAN writer (Linux): CAN_RAW, non-blocking. A full queue (EAGAIN / ENOBUFS) or a downed
 * interface (ENETDOWN) drops the rest of the frame and counts it: the fusion never waits on the bus.
 * The same write / read code carries struct can_frame / canfd_frame over a socketpair in the tests.
 */
#define _DEFAULT_SOURCE 1 /* struct ifreq, SIOCGIFMTU */ /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): the glibc feature macro */
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include "good/good_can.h"
#include "good_core_internal.h"

static good_status_t set_nonblock(int fd)
{
    int fl = fcntl(fd, F_GETFL, 0);
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0) return GOOD_ERR_IO;
    return GOOD_OK;
}

good_status_t good_can_writer_attach(good_can_writer_t *w, int fd, bool fd_frames)
{
    GOOD_ASSERT_OR_RETURN(w != NULL && fd >= 0, GOOD_ERR_INVAL);
    memset(w, 0, sizeof *w);
    w->fd = -1;
    if (set_nonblock(fd) < 0) return GOOD_ERR_IO;
    w->fd = fd;
    w->fd_mode = fd_frames;
    w->own_fd = false;
    return GOOD_OK;
}

good_status_t good_can_writer_open(good_can_writer_t *w, const char *ifname, bool fd_frames)
{
    struct sockaddr_can addr;
    struct ifreq ifr;
    unsigned idx;
    int s;
    GOOD_ASSERT_OR_RETURN(w != NULL && ifname != NULL, GOOD_ERR_INVAL);
    memset(w, 0, sizeof *w);
    w->fd = -1;
    if (strlen(ifname) >= IFNAMSIZ) return GOOD_ERR_INVAL;
    s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) {
        w->stats.last_errno = errno;
        return GOOD_ERR_IO;
    }
    idx = if_nametoindex(ifname);
    if (idx == 0) goto fail;
    /* write only: no receive filter, so nothing queues up on the receive side */
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0) < 0) goto fail;
    if (fd_frames) {
        int on = 1;
        memset(&ifr, 0, sizeof ifr);
        memcpy(ifr.ifr_name, ifname, strlen(ifname));
        if (ioctl(s, SIOCGIFMTU, &ifr) < 0) goto fail;
        if (ifr.ifr_mtu != (int)CANFD_MTU) {
            errno = EPROTONOSUPPORT;
            goto fail;
        }
        if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) goto fail;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(s, (const struct sockaddr *)(const void *)&addr, sizeof addr) < 0) goto fail;
    if (set_nonblock(s) < 0) goto fail;
    w->fd = s;
    w->fd_mode = fd_frames;
    w->own_fd = true;
    return GOOD_OK;
fail:
    w->stats.last_errno = errno;
    close(s);
    return GOOD_ERR_IO;
}

void good_can_writer_close(good_can_writer_t *w)
{
    if (w == NULL) return;
    if (w->own_fd && w->fd >= 0) close(w->fd);
    w->fd = -1;
}

good_status_t good_can_writer_send(good_can_writer_t *w, const good_can_frame_t *f, size_t *n_sent)
{
    size_t i;
    good_status_t ret = GOOD_OK;
    GOOD_ASSERT_OR_RETURN(w != NULL && f != NULL, GOOD_ERR_INVAL);
    if (n_sent != NULL) *n_sent = 0;
    if (w->fd < 0) return GOOD_ERR_STATE;
    if (f->fd && !w->fd_mode) return GOOD_ERR_INVAL;
    if (f->n_msgs == 0) return GOOD_OK;
    w->stats.frames++;
    for (i = 0; i < f->n_msgs; i++) {
        const good_can_msg_t *m = &f->msg[i];
        union {
            struct can_frame c;
            struct canfd_frame fd;
        } u;
        size_t mtu;
        ssize_t r;
        int tries;
        memset(&u, 0, sizeof u);
        if (f->fd) {
            u.fd.can_id = m->id & CAN_SFF_MASK;
            u.fd.len = m->len;
            u.fd.flags = CANFD_BRS;
            memcpy(u.fd.data, m->data, m->len);
            mtu = CANFD_MTU;
        } else {
            if (m->len > 8u) return GOOD_ERR_INVAL;
            u.c.can_id = m->id & CAN_SFF_MASK;
            u.c.can_dlc = m->len;
            memcpy(u.c.data, m->data, m->len);
            mtu = CAN_MTU;
        }
        r = -1;
        for (tries = 0; tries < 2; tries++) { /* one retry after EINTR, never a wait */
            r = send(w->fd, &u, mtu, MSG_NOSIGNAL); /* no SIGPIPE from a closed peer */
            if (r >= 0 || errno != EINTR) break;
        }
        if (r == (ssize_t)mtu) {
            w->stats.msgs_sent++;
            if (n_sent != NULL) (*n_sent)++;
            continue;
        }
        /* dropped: this message and the rest of the frame */
        w->stats.last_errno = r < 0 ? errno : EMSGSIZE;
        w->stats.msgs_dropped += (uint32_t)(f->n_msgs - i);
        w->stats.frames_partial++;
        if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
            w->stats.n_queue_full++;
            ret = GOOD_NOTE_TRUNCATED;
        } else if (r < 0 && (errno == ENETDOWN || errno == ENXIO || errno == ENODEV)) {
            w->stats.n_net_down++;
            ret = GOOD_ERR_IO;
        } else {
            w->stats.n_other_error++;
            ret = GOOD_ERR_IO;
        }
        break;
    }
    return ret;
}

good_status_t good_can_read(int fd, good_can_msg_t *m, bool *fd_frame)
{
    union {
        struct can_frame c;
        struct canfd_frame fd;
    } u;
    ssize_t r;
    GOOD_ASSERT_OR_RETURN(m != NULL && fd >= 0, GOOD_ERR_INVAL);
    memset(&u, 0, sizeof u);
    r = recv(fd, &u, sizeof u, MSG_DONTWAIT); /* never waits */
    if (r < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? GOOD_NOTE_TRUNCATED : GOOD_ERR_IO;
    memset(m, 0, sizeof *m);
    if (r == (ssize_t)CAN_MTU) {
        if (u.c.can_dlc > 8u) return GOOD_ERR_IO;
        m->id = u.c.can_id & CAN_SFF_MASK;
        m->len = u.c.can_dlc;
        memcpy(m->data, u.c.data, m->len);
        if (fd_frame != NULL) *fd_frame = false;
        return GOOD_OK;
    }
    if (r == (ssize_t)CANFD_MTU) {
        if (u.fd.len > 64u) return GOOD_ERR_IO;
        m->id = u.fd.can_id & CAN_SFF_MASK;
        m->len = u.fd.len;
        memcpy(m->data, u.fd.data, m->len);
        if (fd_frame != NULL) *fd_frame = true;
        return GOOD_OK;
    }
    return GOOD_ERR_IO;
}
