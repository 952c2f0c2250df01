/*
 * src_comedi.c - a DAQ board through comedilib: one hardware-timed
 * streaming analogue-input command over every configured channel, so all
 * channels share the board's clock (acquisition reference, section 2).
 *
 * What comedi makes us handle, and how:
 *  - comedi_get_cmd_generic_timed() fills a command with a two-scan stop
 *    condition; we set TRIG_NONE (continuous), then run
 *    comedi_command_test twice because each pass may adjust arguments,
 *    and store the timing the board actually accepted (scan_begin_arg, or
 *    convert_arg x channels when the scan follows the conversions).
 *  - read() on comedi_fileno() returns bytes, not scans: a partial scan is
 *    kept and completed by the next read.  Samples are 4 bytes when the
 *    subdevice says SDF_LSAMPL, else 2 (native byte order, as the kernel
 *    writes them).
 *  - read() returning -1/EPIPE is a buffer overrun (or hardware error):
 *    the command has stopped; the caller records it and restarts.  EINTR
 *    and EAGAIN are "nothing yet".  0 is the end of the stream.
 *  - SDF_SOFT_CALIBRATED boards convert through the polynomial of the
 *    board's calibration file (calib_conv_from_comedi_file); others use
 *    the range's linear map.  Clipping (raw 0 or maxdata) is found by the
 *    pipeline for every source alike.
 */
#include "daq/source.h"

#include <comedilib.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/log.h"
#include "common/util.h"

struct csrc {
	comedi_t *dev;
	char device[DAQ_PATH_MAX];
	unsigned subdev;
	int nch;
	int bytes;			/* per sample */
	comedi_cmd cmd;
	unsigned chanlist[DAQ_MAX_CHANNELS];
	long kbuf;
	int fd;
	int running;
	unsigned char *rbuf;		/* leftover bytes of a partial scan, then new bytes */
	size_t rcap, rlen;
};

static const char *
cerr(void)
{
	return comedi_strerror(comedi_errno());
}

static int
aref_of(const char *s)
{
	if (strcmp(s, "common") == 0)
		return AREF_COMMON;
	if (strcmp(s, "diff") == 0)
		return AREF_DIFF;
	if (strcmp(s, "other") == 0)
		return AREF_OTHER;
	return AREF_GROUND;
}

static const char *
trig_name(unsigned src)
{
	switch (src) {
	case TRIG_NONE: return "TRIG_NONE";
	case TRIG_NOW: return "TRIG_NOW";
	case TRIG_FOLLOW: return "TRIG_FOLLOW";
	case TRIG_TIMER: return "TRIG_TIMER";
	case TRIG_COUNT: return "TRIG_COUNT";
	case TRIG_EXT: return "TRIG_EXT";
	case TRIG_INT: return "TRIG_INT";
	}
	return "?";
}

static int
cs_start(struct daq_source *src, struct util_err *err)
{
	struct csrc *c = src->priv;
	comedi_cmd cmd = c->cmd;
	int fl;

	if (c->running)
		return 0;
	if (c->kbuf > 0 && comedi_set_buffer_size(c->dev, c->subdev, (unsigned)c->kbuf) < 0)
		log_warnx("%s: comedi_set_buffer_size %ld: %s", c->device, c->kbuf, cerr());
	cmd.chanlist = c->chanlist;
	if (comedi_command(c->dev, &cmd) < 0)
		return util_err_set(err, c->device, 0, NULL, "comedi_command: %s", cerr());
	c->fd = comedi_fileno(c->dev);
	if (c->fd < 0)
		return util_err_set(err, c->device, 0, NULL, "comedi_fileno: %s", cerr());
	fl = fcntl(c->fd, F_GETFL);
	if (fl >= 0)
		fcntl(c->fd, F_SETFL, fl | O_NONBLOCK);
	c->rlen = 0;
	c->running = 1;
	return 0;
}

static long
cs_read(struct daq_source *src, uint32_t *buf, size_t max, int64_t *first_scan, int *flags,
    struct util_err *err)
{
	struct csrc *c = src->priv;
	size_t scan_bytes = (size_t)c->bytes * (size_t)c->nch, want, n, k, used;
	ssize_t r;
	int i;

	*flags = 0;
	*first_scan = -1;
	if (!c->running)
		return 0;
	want = max * scan_bytes;
	if (want > c->rcap) {
		unsigned char *nb = realloc(c->rbuf, want);
		if (nb == NULL)
			return util_err_set(err, c->device, 0, NULL, "out of memory"), -1L;
		c->rbuf = nb;
		c->rcap = want;
	}
	if (c->rlen >= want)
		r = 0;
	else
		r = read(c->fd, c->rbuf + c->rlen, want - c->rlen);
	if (r < 0) {
		if (errno == EINTR || errno == EAGAIN)
			return 0;
		if (errno == EPIPE) {
			/* the kernel delivered everything buffered before saying so */
			*flags = DAQ_READ_OVERRUN;
			c->running = 0;
			comedi_cancel(c->dev, c->subdev);
			c->rlen = 0;
			return 0;
		}
		return util_err_set(err, c->device, 0, NULL, "read: %s", strerror(errno)), -1L;
	}
	if (r == 0 && c->rlen < want) {
		*flags = DAQ_READ_STOPPED;
		c->running = 0;
		return 0;
	}
	c->rlen += (size_t)r;
	n = c->rlen / scan_bytes;
	for (k = 0; k < n; k++)
		for (i = 0; i < c->nch; i++) {
			const unsigned char *p = c->rbuf + k * scan_bytes + (size_t)i * (size_t)c->bytes;
			if (c->bytes == 4) {
				lsampl_t v;
				memcpy(&v, p, sizeof v);
				buf[k * (size_t)c->nch + (size_t)i] = v;
			} else {
				sampl_t v;
				memcpy(&v, p, sizeof v);
				buf[k * (size_t)c->nch + (size_t)i] = v;
			}
		}
	used = n * scan_bytes;
	memmove(c->rbuf, c->rbuf + used, c->rlen - used);
	c->rlen -= used;
	return (long)n;
}

static void
cs_stop(struct daq_source *src)
{
	struct csrc *c = src->priv;

	if (c->running)
		comedi_cancel(c->dev, c->subdev);
	c->running = 0;
	c->rlen = 0;
}

static void
cs_close(struct daq_source *src)
{
	struct csrc *c = src->priv;

	cs_stop(src);
	if (c->dev)
		comedi_close(c->dev);
	free(c->rbuf);
	free(c);
}

static int
cs_poll_fd(struct daq_source *src)
{
	struct csrc *c = src->priv;

	return c->running ? c->fd : -1;
}

static int
cs_poll_ms(struct daq_source *src)
{
	return 100;
}

static const struct daq_source_ops comedi_ops = {
	.name = "comedi",
	.start = cs_start,
	.read = cs_read,
	.stop = cs_stop,
	.close = cs_close,
	.poll_fd = cs_poll_fd,
	.poll_ms = cs_poll_ms,
};

int
daq_comedi_open(const struct daq_config *cfg, struct daq_source **out, struct util_err *err)
{
	struct daq_source *src;
	struct csrc *c;
	comedi_cmd *cmd;
	int flags, rc, i, soft;
	unsigned period_ns;
	char *calpath = NULL;

	*out = NULL;
	if ((src = calloc(1, sizeof *src)) == NULL || (c = calloc(1, sizeof *c)) == NULL) {
		free(src);
		return util_err_set(err, cfg->device, 0, NULL, "out of memory");
	}
	src->ops = &comedi_ops;
	src->priv = c;
	c->fd = -1;
	c->nch = cfg->nch;
	c->subdev = (unsigned)cfg->subdevice;
	c->kbuf = cfg->kernel_buffer_bytes;
	snprintf(c->device, sizeof c->device, "%s", cfg->device);
	if ((c->dev = comedi_open(cfg->device)) == NULL) {
		util_err_set(err, cfg->path, cfg->device_line, "daq.device", "%s: comedi_open: %s", cfg->device,
		    cerr());
		goto fail;
	}
	if (comedi_get_subdevice_type(c->dev, c->subdev) != COMEDI_SUBD_AI) {
		util_err_set(err, cfg->path, cfg->subdevice_line, "daq.subdevice",
		    "%s subdevice %u is not an analogue input", cfg->device, c->subdev);
		goto fail;
	}
	if ((flags = comedi_get_subdevice_flags(c->dev, c->subdev)) < 0) {
		util_err_set(err, cfg->path, cfg->subdevice_line, "daq.subdevice", "%s: %s", cfg->device, cerr());
		goto fail;
	}
	if (!(flags & SDF_CMD_READ)) {
		util_err_set(err, cfg->path, cfg->subdevice_line, "daq.subdevice",
		    "%s subdevice %u cannot stream (no SDF_CMD_READ)", cfg->device, c->subdev);
		goto fail;
	}
	c->bytes = (flags & SDF_LSAMPL) ? 4 : 2;
	soft = (flags & SDF_SOFT_CALIBRATED) != 0;
	if (soft)
		calpath = comedi_get_default_calibration_path(c->dev);
	for (i = 0; i < cfg->nch; i++) {
		const struct daq_channel_cfg *cc = &cfg->ch[i];
		struct daq_src_chan *ic = &src->info.ch[i];
		comedi_range *rg;
		struct calib_conv conv;
		lsampl_t maxdata;

		maxdata = comedi_get_maxdata(c->dev, c->subdev, (unsigned)cc->comedi_channel);
		rg = comedi_get_range(c->dev, c->subdev, (unsigned)cc->comedi_channel,
		    (unsigned)cc->range);
		/*
		 * Each names its key's line (tankd.conf(5)), not the header's: no
		 * maxdata is the input the board has not, a range refused with
		 * the input there is the range.
		 */
		if (maxdata == 0 || rg == NULL) {
			util_err_set(err, cfg->path, maxdata == 0 ? cc->channel_line : cc->range_line,
			    maxdata == 0 ? "channel" : "range",
			    "[channel %s]: input %d range %d does not exist on %s: %s", cc->name,
			    cc->comedi_channel, cc->range, cfg->device, cerr());
			goto fail;
		}
		if (c->bytes == 2 && maxdata > 0xffff) {
			util_err_set(err, cfg->path, cc->channel_line, "channel",
			    "[channel %s]: maxdata %lu in 2-byte samples", cc->name,
			    (unsigned long)maxdata);
			goto fail;
		}
		ic->range_min = rg->min;
		ic->range_max = rg->max;
		snprintf(ic->range_unit, sizeof ic->range_unit, "%s",
		    rg->unit == UNIT_mA ? "mA" : rg->unit == UNIT_volt ? "V" : "?");
		ic->maxdata = maxdata;
		if (soft && calpath != NULL && calib_conv_from_comedi_file(&conv, calpath, c->subdev,
		    (unsigned)cc->comedi_channel, (unsigned)cc->range, rg->min, rg->max, maxdata,
		    err) == 0)
			calib_conv_format(&conv, ic->converter, sizeof ic->converter);
		else {
			if (soft)
				log_warnx("%s: soft-calibrated board without a usable calibration file "
				    "(%s); [channel %s] uses the range's linear map; run "
				    "comedi_soft_calibrate", cfg->device, calpath ? calpath : "none",
				    cc->name);
			calib_conv_linear(&conv, rg->min, rg->max, maxdata);
			calib_conv_format(&conv, ic->converter, sizeof ic->converter);
		}
		c->chanlist[i] = CR_PACK((unsigned)cc->comedi_channel, (unsigned)cc->range,
		    aref_of(cc->aref));
	}
	free(calpath);
	calpath = NULL;

	cmd = &c->cmd;
	period_ns = (unsigned)llround(1e9 / cfg->rate_hz);
	if (comedi_get_cmd_generic_timed(c->dev, c->subdev, cmd, (unsigned)c->nch, period_ns) < 0) {
		util_err_set(err, cfg->path, cfg->rate_hz_line, "daq.rate_hz",
		    "%s cannot time %d channel%s at %g Hz: %s", cfg->device, c->nch,
		    util_plural_s(c->nch), cfg->rate_hz, cerr());
		goto fail;
	}
	cmd->chanlist = c->chanlist;
	cmd->chanlist_len = (unsigned)c->nch;
	cmd->scan_end_arg = (unsigned)c->nch;
	cmd->stop_src = TRIG_NONE;
	cmd->stop_arg = 0;
	/* twice: the first pass may adjust the arguments, the second must accept them */
	rc = comedi_command_test(c->dev, cmd);
	if (rc >= 0)
		rc = comedi_command_test(c->dev, cmd);
	if (rc != 0) {
		util_err_set(err, cfg->path, cfg->rate_hz_line, "daq.rate_hz",
		    "%s refuses the streaming command (comedi_command_test stage %d%s%s)",
		    cfg->device, rc, rc < 0 ? ": " : "", rc < 0 ? cerr() : "");
		goto fail;
	}
	if (cmd->scan_begin_src == TRIG_TIMER)
		src->info.scan_period_ns = cmd->scan_begin_arg;
	else if (cmd->scan_begin_src == TRIG_FOLLOW && cmd->convert_src == TRIG_TIMER)
		src->info.scan_period_ns = (int64_t)cmd->convert_arg * c->nch;
	else {
		util_err_set(err, cfg->path, cfg->rate_hz_line, "daq.rate_hz",
		    "%s: the accepted command is not timer-driven (scan_begin %s, convert %s)",
		    cfg->device, trig_name(cmd->scan_begin_src), trig_name(cmd->convert_src));
		goto fail;
	}
	if (src->info.scan_period_ns <= 0) {
		util_err_set(err, cfg->path, cfg->rate_hz_line, "daq.rate_hz", "%s accepted a zero scan period",
		    cfg->device);
		goto fail;
	}
	src->info.convert_period_ns = cmd->convert_src == TRIG_TIMER ? cmd->convert_arg : 0;
	src->info.nchan = c->nch;
	src->info.sample_bytes = c->bytes;
	src->info.time_scale = 1.0;
	snprintf(src->info.name, sizeof src->info.name, "comedi %.50s", cfg->device);
	snprintf(src->info.timing, sizeof src->info.timing,
	    "comedi %s subdevice %u: start %s %u, scan_begin %s %u, convert %s %u, "
	    "scan_end %s %u, stop %s %u; %d-byte samples%s; asked %u ns a scan",
	    cfg->device, c->subdev, trig_name(cmd->start_src), cmd->start_arg,
	    trig_name(cmd->scan_begin_src), cmd->scan_begin_arg, trig_name(cmd->convert_src),
	    cmd->convert_arg, trig_name(cmd->scan_end_src), cmd->scan_end_arg,
	    trig_name(cmd->stop_src), cmd->stop_arg, c->bytes, soft ? ", soft-calibrated" : "",
	    period_ns);
	if (src->info.scan_period_ns != (int64_t)period_ns)
		log_info("%s: asked %u ns a scan, the board runs at %lld ns", cfg->device, period_ns,
		    (long long)src->info.scan_period_ns);
	*out = src;
	return 0;
fail:
	free(calpath);
	cs_close(src);
	free(src);
	return -1;
}
