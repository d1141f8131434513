// SPDX-License-Identifier: GPL-2.0
/*
 * spi-capture: a fake SPI controller for scanshade's kernel-VM test
 * (scripts/kernel-vm-test.sh). It registers bus `bus_num` with one spidev
 * child on chip select 0, so userspace sees /dev/spidev<bus_num>.0.
 *
 * Every transfer's tx bytes are appended to a buffer in scanshade-fw's
 * --spi-log format (docs/firmware.md, spec/tools.md): one byte for the D/C
 * level, the length as a 32-bit little-endian number, then the bytes. The D/C
 * level is the one the line has *at that moment*, read from the GPIO chip
 * labelled `gpio_label` (a gpio-sim bank) at offset `dc_line`. A second buffer
 * gets one byte per transfer: bit 0 D/C, bit 1 RESET, bit 2 backlight (raw
 * line levels), so a test can see when the backlight was lit, and a third
 * the clock each transfer asked for (speed_hz, u32 little-endian).
 *
 * debugfs (under /sys/kernel/debug/spi-capture/):
 *   log     the transfers, --spi-log format (read)
 *   levels  one byte per transfer (read)
 *   clocks  one u32 LE per transfer: its speed_hz (read)
 *   stats   text: transfers, bytes, longest transfer, clocks, overflow, errors
 *   clear   write anything to empty both buffers and the counters
 * rx buffers, if any, are filled with 0xff (a panel's MISO idles high).
 */
#include <linux/debugfs.h>
#include <linux/fs.h>
#include <linux/gpio/consumer.h>
#include <linux/gpio/driver.h>
#include <linux/module.h>
#include <linux/mutex.h>
#include <linux/platform_device.h>
#include <linux/seq_file.h>
#include <linux/spi/spi.h>
#include <linux/string.h>
#include <linux/uaccess.h>
#include <linux/version.h>
#include <linux/vmalloc.h>
#include <asm/unaligned.h>
#if LINUX_VERSION_CODE < KERNEL_VERSION(6, 7, 0)
/* gpiochip_get_desc() is exported but declared in the private header, copied
 * next to this file from the kernel source with gpio-sim.c. */
#include "gpiolib.h"
#endif

static char *gpio_label = "scanshade-sim";
module_param(gpio_label, charp, 0444);
MODULE_PARM_DESC(gpio_label, "label of the GPIO chip that carries D/C, RESET and backlight");
static int dc_line;
module_param(dc_line, int, 0444);
static int reset_line = 1;
module_param(reset_line, int, 0444);
static int backlight_line = 2;
module_param(backlight_line, int, 0444);
static int bus_num = 2;
module_param(bus_num, int, 0444);
static unsigned int capacity_mb = 32;
module_param(capacity_mb, uint, 0444);

static struct platform_device *pdev;
static struct spi_controller *ctlr;
static struct dentry *dir;
static DEFINE_MUTEX(cap_lock);
static u8 *log_buf, *lev_buf;
static __le32 *hz_buf;
static size_t log_cap, lev_cap, log_len, lev_len;
static u64 n_transfers, n_bytes;
static u32 max_len, min_hz, max_hz;
static bool overflow;
static int gpio_errors, last_gpio_err;

#if LINUX_VERSION_CODE < KERNEL_VERSION(6, 7, 0)
static int match_label(struct gpio_chip *c, void *data)
{
	return c->label && !strcmp(c->label, data);
}
#endif

/* The raw level of one line of the chip labelled gpio_label, or -errno. The
 * line is requested by userspace (scanshade-fw); reading the value of a line
 * someone else holds is what a logic analyser does, and gpiolib allows it. */
static int line_level(int offset)
{
	struct gpio_desc *desc;
	int v;
#if LINUX_VERSION_CODE >= KERNEL_VERSION(6, 7, 0)
	struct gpio_device *gdev;

	if (offset < 0)
		return 0;
	gdev = gpio_device_find_by_label(gpio_label);
	if (!gdev)
		return -ENODEV;
	desc = gpio_device_get_desc(gdev, offset);
	v = IS_ERR(desc) ? PTR_ERR(desc) : gpiod_get_raw_value_cansleep(desc);
	gpio_device_put(gdev);
	return v;
#else
	struct gpio_chip *gc;

	if (offset < 0)
		return 0;
	gc = gpiochip_find(gpio_label, match_label);
	if (!gc)
		return -ENODEV;
	desc = gpiochip_get_desc(gc, offset);
	if (IS_ERR(desc))
		return PTR_ERR(desc);
	v = gpiod_get_raw_value_cansleep(desc);
	return v;
#endif
}

static int cap_transfer_one(struct spi_controller *c, struct spi_device *spi,
			    struct spi_transfer *t)
{
	const int dc = line_level(dc_line);
	const int rst = line_level(reset_line);
	const int bl = line_level(backlight_line);

	mutex_lock(&cap_lock);
	if (dc < 0 || rst < 0 || bl < 0) {
		gpio_errors++;
		last_gpio_err = dc < 0 ? dc : rst < 0 ? rst : bl;
	}
	n_transfers++;
	n_bytes += t->len;
	if (t->len > max_len)
		max_len = t->len;
	if (t->speed_hz && (!min_hz || t->speed_hz < min_hz))
		min_hz = t->speed_hz;
	if (t->speed_hz > max_hz)
		max_hz = t->speed_hz;
	if (log_len + 5 + t->len > log_cap || lev_len + 1 > lev_cap) {
		overflow = true;
	} else {
		log_buf[log_len] = dc > 0;
		put_unaligned_le32(t->len, log_buf + log_len + 1);
		if (t->tx_buf)
			memcpy(log_buf + log_len + 5, t->tx_buf, t->len);
		else
			memset(log_buf + log_len + 5, 0, t->len);
		log_len += 5 + t->len;
		hz_buf[lev_len] = cpu_to_le32(t->speed_hz);
		lev_buf[lev_len++] = (dc > 0) | (rst > 0) << 1 | (bl > 0) << 2;
	}
	mutex_unlock(&cap_lock);
	if (t->rx_buf)
		memset(t->rx_buf, 0xff, t->len);
	return 0;
}

static ssize_t log_read(struct file *f, char __user *u, size_t n, loff_t *pos)
{
	ssize_t r;

	mutex_lock(&cap_lock);
	r = simple_read_from_buffer(u, n, pos, log_buf, log_len);
	mutex_unlock(&cap_lock);
	return r;
}

static ssize_t levels_read(struct file *f, char __user *u, size_t n, loff_t *pos)
{
	ssize_t r;

	mutex_lock(&cap_lock);
	r = simple_read_from_buffer(u, n, pos, lev_buf, lev_len);
	mutex_unlock(&cap_lock);
	return r;
}

static ssize_t clocks_read(struct file *f, char __user *u, size_t n, loff_t *pos)
{
	ssize_t r;

	mutex_lock(&cap_lock);
	r = simple_read_from_buffer(u, n, pos, hz_buf, lev_len * sizeof(*hz_buf));
	mutex_unlock(&cap_lock);
	return r;
}

static ssize_t clear_write(struct file *f, const char __user *u, size_t n, loff_t *pos)
{
	mutex_lock(&cap_lock);
	log_len = lev_len = 0;
	n_transfers = n_bytes = 0;
	max_len = min_hz = max_hz = 0;
	overflow = false;
	gpio_errors = last_gpio_err = 0;
	mutex_unlock(&cap_lock);
	return n;
}

static int stats_show(struct seq_file *s, void *unused)
{
	mutex_lock(&cap_lock);
	seq_printf(s, "transfers %llu\nbytes %llu\nmax_len %u\nmin_hz %u\nmax_hz %u\n"
		   "log_bytes %zu\noverflow %d\ngpio_errors %d\nlast_gpio_err %d\n",
		   n_transfers, n_bytes, max_len, min_hz, max_hz, log_len, overflow,
		   gpio_errors, last_gpio_err);
	mutex_unlock(&cap_lock);
	return 0;
}
DEFINE_SHOW_ATTRIBUTE(stats);

static const struct file_operations log_fops = {
	.owner = THIS_MODULE, .read = log_read, .llseek = default_llseek,
};
static const struct file_operations levels_fops = {
	.owner = THIS_MODULE, .read = levels_read, .llseek = default_llseek,
};
static const struct file_operations clocks_fops = {
	.owner = THIS_MODULE, .read = clocks_read, .llseek = default_llseek,
};
static const struct file_operations clear_fops = {
	.owner = THIS_MODULE, .write = clear_write, .llseek = noop_llseek,
};

static void cap_free(void)
{
	debugfs_remove_recursive(dir);
	vfree(log_buf);
	vfree(lev_buf);
	vfree(hz_buf);
}

static int __init cap_init(void)
{
	/* "dh2228fv" is in spidev's id table: the child binds to spidev. */
	struct spi_board_info bi = { .modalias = "dh2228fv", .max_speed_hz = 125000000,
				     .chip_select = 0 };
	int ret;

	log_cap = (size_t)capacity_mb << 20;
	lev_cap = log_cap / 8;
	log_buf = vmalloc(log_cap);
	lev_buf = vmalloc(lev_cap);
	hz_buf = vmalloc(lev_cap * sizeof(*hz_buf));
	if (!log_buf || !lev_buf || !hz_buf) {
		cap_free();
		return -ENOMEM;
	}
	dir = debugfs_create_dir("spi-capture", NULL);
	debugfs_create_file("log", 0444, dir, NULL, &log_fops);
	debugfs_create_file("levels", 0444, dir, NULL, &levels_fops);
	debugfs_create_file("clocks", 0444, dir, NULL, &clocks_fops);
	debugfs_create_file("stats", 0444, dir, NULL, &stats_fops);
	debugfs_create_file("clear", 0200, dir, NULL, &clear_fops);

	pdev = platform_device_register_simple("spi-capture", bus_num, NULL, 0);
	if (IS_ERR(pdev)) {
		cap_free();
		return PTR_ERR(pdev);
	}
#if LINUX_VERSION_CODE >= KERNEL_VERSION(6, 2, 0)
	ctlr = spi_alloc_host(&pdev->dev, 0);
#else
	ctlr = spi_alloc_master(&pdev->dev, 0);
#endif
	if (!ctlr) {
		platform_device_unregister(pdev);
		cap_free();
		return -ENOMEM;
	}
	ctlr->bus_num = bus_num;
	ctlr->num_chipselect = 1;
	ctlr->transfer_one = cap_transfer_one;
	ctlr->mode_bits = SPI_CPOL | SPI_CPHA | SPI_CS_HIGH | SPI_LSB_FIRST;
	ctlr->bits_per_word_mask = SPI_BPW_MASK(8) | SPI_BPW_MASK(16);
	ret = spi_register_controller(ctlr);
	if (ret) {
		spi_controller_put(ctlr);
		platform_device_unregister(pdev);
		cap_free();
		return ret;
	}
	if (!spi_new_device(ctlr, &bi))
		pr_warn("spi-capture: could not create the spidev child\n");
	return 0;
}

static void __exit cap_exit(void)
{
	spi_unregister_controller(ctlr);
	platform_device_unregister(pdev);
	cap_free();
}

module_init(cap_init);
module_exit(cap_exit);
MODULE_DESCRIPTION("SPI controller that records every transfer with the D/C line level");
MODULE_LICENSE("GPL");
